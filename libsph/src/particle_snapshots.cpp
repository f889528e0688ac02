#include "granval/sph/io/particle_snapshots.hpp"

#include "granval/core/error.hpp"
#include "granval/sph/base/particles.hpp"
#include "granval/sph/operators/surface_profile.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace granval::sph::io {
namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return {};
    return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("particle file '" + path.string() + "' cannot be opened");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string fmt(double v) {
    std::ostringstream ss;
    ss.precision(10);
    ss << v;
    return ss.str();
}

/// A number at the start of `s` (after blanks), or nullopt.
std::optional<double> parse_number(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
        s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
        s.remove_suffix(1);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0.0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || p != s.data() + s.size()) return std::nullopt;
    return v;
}

/// The last decimal number in `s` (digits with an optional fraction and exponent), or nullopt.
std::optional<double> last_number(const std::string& s) {
    std::optional<double> found;
    for (std::size_t i = 0; i < s.size();) {
        if (!std::isdigit(static_cast<unsigned char>(s[i]))) {
            ++i;
            continue;
        }
        std::size_t j = i;
        if (j > 0 && (s[j - 1] == '-' || s[j - 1] == '.')) --j;
        if (j > 0 && s[j] == '.' && s[j - 1] == '-') --j;
        std::size_t k = i;
        while (k < s.size() && (std::isdigit(static_cast<unsigned char>(s[k])) || s[k] == '.'))
            ++k;
        if (k + 1 < s.size() && (s[k] == 'e' || s[k] == 'E') &&
            (std::isdigit(static_cast<unsigned char>(s[k + 1])) ||
             ((s[k + 1] == '-' || s[k + 1] == '+') && k + 2 < s.size() &&
              std::isdigit(static_cast<unsigned char>(s[k + 2]))))) {
            k += 2;
            while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])))
                ++k;
        }
        if (auto v = parse_number(std::string_view(s).substr(j, k - j))) found = v;
        i = k;
    }
    return found;
}

/// Named per-particle fields of one snapshot, before the selection and the choice of x and y.
struct RawSnapshot {
    std::string source;
    std::optional<double> time;
    std::size_t n = 0;
    std::map<std::string, std::vector<double>> fields; ///< lower-case names
};

const std::vector<double>* find_field(const RawSnapshot& r, const std::string& name) {
    const auto it = r.fields.find(lower(name));
    return it == r.fields.end() ? nullptr : &it->second;
}

std::string field_names(const RawSnapshot& r) {
    std::string s;
    for (const auto& [k, v] : r.fields)
        s += (s.empty() ? "" : ", ") + k;
    return s.empty() ? "none" : s;
}

// ---------------------------------------------------------------- CSV

std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
        if (c == '"') {
            quoted = !quoted;
        } else if (c == ',' && !quoted) {
            out.push_back(trim(cur));
            cur.clear();
        } else {
            cur += c;
        }
    }
    out.push_back(trim(cur));
    return out;
}

std::vector<RawSnapshot> read_csv(const std::filesystem::path& path) {
    std::istringstream in(read_text(path));
    std::string line;
    std::vector<std::string> names;
    std::size_t lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        for (auto& n : split_csv(t))
            names.push_back(lower(n));
        break;
    }
    if (names.empty()) throw Error("particle file '" + path.string() + "': no header line of column names");
    for (auto& n : names) // ParaView's CSV export names the coordinates Points:0, Points:1, Points:2
        if (n == "points:0")
            n = "x";
        else if (n == "points:1")
            n = "y";
        else if (n == "points:2")
            n = "z";
    std::ptrdiff_t time_col = -1;
    for (std::size_t c = 0; c < names.size(); ++c)
        if (names[c] == "t" || names[c] == "time") time_col = static_cast<std::ptrdiff_t>(c);
    std::vector<RawSnapshot> out;
    while (std::getline(in, line)) {
        ++lineno;
        const std::string t = trim(line);
        if (t.empty() || t[0] == '#') continue;
        const auto cells = split_csv(t);
        if (cells.size() != names.size())
            throw Error("particle file '" + path.string() + "' line " + std::to_string(lineno) + ": " +
                        std::to_string(cells.size()) + " values, expected " + std::to_string(names.size()) +
                        " (one per column of the header)");
        std::vector<double> v(cells.size());
        for (std::size_t c = 0; c < cells.size(); ++c) {
            const auto num =
                lower(cells[c]) == "nan" ? std::optional<double>(std::nan("")) : parse_number(cells[c]);
            if (!num)
                throw Error("particle file '" + path.string() + "' line " + std::to_string(lineno) +
                            " column '" + names[c] + "': '" + cells[c] + "' is not a number");
            v[c] = *num;
        }
        std::optional<double> time;
        if (time_col >= 0) time = v[static_cast<std::size_t>(time_col)];
        if (out.empty() || (time_col >= 0 && !(out.back().time == time))) {
            RawSnapshot r;
            r.source = path.string() + (time_col >= 0 ? " (t = " + fmt(*time) + ")" : "");
            r.time = time;
            for (const auto& n : names)
                r.fields[n];
            out.push_back(std::move(r));
        }
        RawSnapshot& r = out.back();
        for (std::size_t c = 0; c < names.size(); ++c)
            r.fields[names[c]].push_back(v[c]);
        ++r.n;
    }
    if (out.empty()) {
        RawSnapshot r;
        r.source = path.string();
        for (const auto& n : names)
            r.fields[n];
        out.push_back(std::move(r));
    }
    return out;
}

// ---------------------------------------------------------------- VTK XML

struct XmlTag {
    std::string name;
    std::map<std::string, std::string> attr; ///< lower-case keys
    std::size_t begin = 0, end = 0;          ///< the tag's '<' and one past its '>'
    bool self_closing = false;
};

/// The next start tag at or after `pos` named `name` (case-sensitive), or nullopt.
std::optional<XmlTag> next_tag(const std::string& s, const std::string& name, std::size_t pos,
                               std::size_t limit = std::string::npos) {
    for (std::size_t p = s.find("<" + name, pos); p != std::string::npos && p < limit;
         p = s.find("<" + name, p + 1)) {
        const char after = p + 1 + name.size() < s.size() ? s[p + 1 + name.size()] : '>';
        if (!(std::isspace(static_cast<unsigned char>(after)) || after == '>' || after == '/')) continue;
        const std::size_t close = s.find('>', p);
        if (close == std::string::npos) return std::nullopt;
        XmlTag t;
        t.name = name;
        t.begin = p;
        t.end = close + 1;
        t.self_closing = s[close - 1] == '/';
        const std::string body = s.substr(p + 1 + name.size(), close - p - 1 - name.size());
        for (std::size_t i = 0; i < body.size();) {
            while (i < body.size() && (std::isspace(static_cast<unsigned char>(body[i])) || body[i] == '/'))
                ++i;
            const std::size_t eq = body.find('=', i);
            if (eq == std::string::npos) break;
            const std::string key = lower(trim(body.substr(i, eq - i)));
            std::size_t q = eq + 1;
            while (q < body.size() && std::isspace(static_cast<unsigned char>(body[q])))
                ++q;
            if (q >= body.size() || (body[q] != '"' && body[q] != '\'')) break;
            const std::size_t qe = body.find(body[q], q + 1);
            if (qe == std::string::npos) break;
            t.attr[key] = body.substr(q + 1, qe - q - 1);
            i = qe + 1;
        }
        return t;
    }
    return std::nullopt;
}

std::string attr_or(const XmlTag& t, const std::string& key, const std::string& fallback) {
    const auto it = t.attr.find(key);
    return it == t.attr.end() ? fallback : it->second;
}

std::vector<unsigned char> base64_decode(std::string_view in, const std::string& where) {
    static const auto table = [] {
        std::array<int, 256> t{};
        t.fill(-1);
        const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (int i = 0; i < 64; ++i)
            t[static_cast<unsigned char>(abc[i])] = i;
        return t;
    }();
    std::vector<unsigned char> out;
    std::uint32_t acc = 0;
    int bits = 0;
    for (char c : in) {
        if (std::isspace(static_cast<unsigned char>(c))) continue;
        if (c == '=') break;
        const int v = table[static_cast<unsigned char>(c)];
        if (v < 0) throw Error(where + ": '" + std::string(1, c) + "' is not a base64 character");
        acc = (acc << 6) | static_cast<std::uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFFu));
        }
    }
    return out;
}

std::size_t vtk_type_size(const std::string& type, const std::string& where) {
    static const std::map<std::string, std::size_t> sizes = {
        {"Int8", 1},   {"UInt8", 1}, {"Int16", 2},  {"UInt16", 2},  {"Int32", 4},
        {"UInt32", 4}, {"Int64", 8}, {"UInt64", 8}, {"Float32", 4}, {"Float64", 8}};
    const auto it = sizes.find(type);
    if (it == sizes.end())
        throw Error(where + ": DataArray type '" + type +
                    "', expected one of Int8..UInt64, Float32, Float64");
    return it->second;
}

template <class T>
T load(const unsigned char* p, bool swap) {
    std::array<unsigned char, sizeof(T)> b{};
    std::memcpy(b.data(), p, sizeof(T));
    if (swap) std::reverse(b.begin(), b.end());
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
}

double load_value(const std::string& type, const unsigned char* p, bool swap) {
    if (type == "Float64") return load<double>(p, swap);
    if (type == "Float32") return static_cast<double>(load<float>(p, swap));
    if (type == "Int8") return static_cast<double>(load<std::int8_t>(p, swap));
    if (type == "UInt8") return static_cast<double>(load<std::uint8_t>(p, swap));
    if (type == "Int16") return static_cast<double>(load<std::int16_t>(p, swap));
    if (type == "UInt16") return static_cast<double>(load<std::uint16_t>(p, swap));
    if (type == "Int32") return static_cast<double>(load<std::int32_t>(p, swap));
    if (type == "UInt32") return static_cast<double>(load<std::uint32_t>(p, swap));
    if (type == "Int64") return static_cast<double>(load<std::int64_t>(p, swap));
    return static_cast<double>(load<std::uint64_t>(p, swap));
}

struct VtkLayout {
    bool swap = false;
    std::size_t header_bytes = 4;
    std::size_t appended_start = std::string::npos; ///< first byte after the '_' of raw appended data
    std::string appended_encoding;
    const std::string* text = nullptr;
};

std::uint64_t header_value(const std::vector<unsigned char>& b, const VtkLayout& lay) {
    return lay.header_bytes == 8 ? load<std::uint64_t>(b.data(), lay.swap)
                                 : static_cast<std::uint64_t>(load<std::uint32_t>(b.data(), lay.swap));
}

/// Decodes binary data (header + values); `encoded` holds base64 text. VTK encodes the header and the values
/// as one base64 stream or as two (header first); both are accepted.
std::vector<unsigned char> decode_block(std::string_view encoded, const VtkLayout& lay,
                                        const std::string& where) {
    std::vector<unsigned char> all = base64_decode(encoded, where);
    if (all.size() >= lay.header_bytes && header_value(all, lay) == all.size() - lay.header_bytes)
        return {all.begin() + static_cast<std::ptrdiff_t>(lay.header_bytes), all.end()};
    // Header encoded on its own: 4 bytes -> 8 characters, 8 bytes -> 12 characters.
    std::string compact;
    for (char c : encoded)
        if (!std::isspace(static_cast<unsigned char>(c))) compact += c;
    const std::size_t hchars = lay.header_bytes == 8 ? 12 : 8;
    if (compact.size() >= hchars) {
        const auto head = base64_decode(std::string_view(compact).substr(0, hchars), where);
        auto data = base64_decode(std::string_view(compact).substr(hchars), where);
        if (head.size() >= lay.header_bytes && header_value(head, lay) == data.size()) return data;
    }
    throw Error(where + ": binary data whose byte-count header does not match its length");
}

std::vector<double> read_data_array(const XmlTag& tag, const std::string& s, std::size_t count,
                                    const VtkLayout& lay, const std::string& where) {
    const std::string type = attr_or(tag, "type", "Float32");
    const std::string format = lower(attr_or(tag, "format", "ascii"));
    std::vector<double> out;
    if (format == "ascii") {
        const std::size_t close = s.find("</DataArray>", tag.end);
        if (close == std::string::npos) throw Error(where + ": DataArray without </DataArray>");
        std::istringstream in(s.substr(tag.end, close - tag.end));
        std::string tok;
        while (in >> tok) {
            const auto v = lower(tok) == "nan" ? std::optional<double>(std::nan("")) : parse_number(tok);
            if (!v) throw Error(where + ": '" + tok + "' is not a number");
            out.push_back(*v);
        }
    } else {
        const std::size_t size = vtk_type_size(type, where);
        std::vector<unsigned char> bytes;
        if (format == "binary") {
            const std::size_t close = s.find("</DataArray>", tag.end);
            if (close == std::string::npos) throw Error(where + ": DataArray without </DataArray>");
            bytes = decode_block(std::string_view(s).substr(tag.end, close - tag.end), lay, where);
        } else if (format == "appended") {
            if (lay.appended_start == std::string::npos)
                throw Error(where + ": format appended but no AppendedData");
            const auto off = parse_number(attr_or(tag, "offset", ""));
            if (!off || *off < 0) throw Error(where + ": appended DataArray without a valid offset");
            const std::size_t at = lay.appended_start + static_cast<std::size_t>(*off);
            if (lay.appended_encoding == "raw") {
                if (at + lay.header_bytes > s.size())
                    throw Error(where + ": appended offset beyond the file's end");
                std::vector<unsigned char> head(s.begin() + static_cast<std::ptrdiff_t>(at),
                                                s.begin() +
                                                    static_cast<std::ptrdiff_t>(at + lay.header_bytes));
                const std::uint64_t nbytes = header_value(head, lay);
                if (at + lay.header_bytes + nbytes > s.size())
                    throw Error(where + ": appended block of " + std::to_string(nbytes) +
                                " bytes runs past the file's end");
                const auto first = s.begin() + static_cast<std::ptrdiff_t>(at + lay.header_bytes);
                bytes.assign(first, first + static_cast<std::ptrdiff_t>(nbytes));
            } else {
                std::size_t e = at;
                while (e < s.size() && s[e] != '<' && !std::isspace(static_cast<unsigned char>(s[e])))
                    ++e;
                // Blocks follow each other without separators: decode the header, then exactly its bytes.
                const std::size_t hchars = lay.header_bytes == 8 ? 12 : 8;
                const auto head = base64_decode(std::string_view(s).substr(at, hchars), where);
                if (head.size() < lay.header_bytes) throw Error(where + ": appended base64 block too short");
                const std::uint64_t nbytes = header_value(head, lay);
                const std::size_t dchars = static_cast<std::size_t>((nbytes + 2) / 3 * 4);
                bytes = base64_decode(
                    std::string_view(s).substr(at + hchars, std::min(dchars, e - at - hchars)), where);
                if (bytes.size() < nbytes)
                    throw Error(where + ": appended base64 block shorter than its header says");
                bytes.resize(static_cast<std::size_t>(nbytes));
            }
        } else {
            throw Error(where + ": DataArray format '" + format + "', expected ascii, binary or appended");
        }
        if (bytes.size() % size != 0)
            throw Error(where + ": " + std::to_string(bytes.size()) + " bytes of " + type + " data");
        out.resize(bytes.size() / size);
        for (std::size_t i = 0; i < out.size(); ++i)
            out[i] = load_value(type, bytes.data() + i * size, lay.swap);
    }
    if (count != 0 && out.size() != count)
        throw Error(where + ": " + std::to_string(out.size()) + " values, expected " + std::to_string(count));
    return out;
}

std::vector<RawSnapshot> read_vtk_xml(const std::filesystem::path& path) {
    const std::string s = read_text(path);
    const std::string file = "particle file '" + path.string() + "'";
    const auto root = next_tag(s, "VTKFile", 0);
    if (!root) throw Error(file + ": no <VTKFile> element (not VTK XML)");
    const std::string type = attr_or(*root, "type", "");
    if (type != "PolyData" && type != "UnstructuredGrid")
        throw Error(file + ": VTKFile type '" + type + "', expected PolyData or UnstructuredGrid");
    if (root->attr.count("compressor") != 0 && !root->attr.at("compressor").empty())
        throw Error(file + ": compressed data (" + root->attr.at("compressor") +
                    ") is not read; write the file uncompressed");
    VtkLayout lay;
    lay.text = &s;
    lay.swap = (attr_or(*root, "byte_order", "LittleEndian") == "BigEndian") !=
               (std::endian::native == std::endian::big);
    const std::string header = attr_or(*root, "header_type", "UInt32");
    if (header != "UInt32" && header != "UInt64")
        throw Error(file + ": header_type '" + header + "', expected UInt32 or UInt64");
    lay.header_bytes = header == "UInt64" ? 8 : 4;
    if (const auto app = next_tag(s, "AppendedData", 0)) {
        lay.appended_encoding = lower(attr_or(*app, "encoding", "raw"));
        const std::size_t u = s.find('_', app->end);
        if (u == std::string::npos) throw Error(file + ": AppendedData without its '_' marker");
        lay.appended_start = u + 1;
    }
    const std::size_t data_end = lay.appended_start == std::string::npos ? s.size() : lay.appended_start;

    RawSnapshot r;
    r.source = path.string();
    // Time: FieldData arrays TimeValue / TIME / time (first value).
    if (const auto fd = next_tag(s, "FieldData", 0, data_end)) {
        const std::size_t fd_end = s.find("</FieldData>", fd->end);
        for (auto da = next_tag(s, "DataArray", fd->end, fd_end); da;
             da = next_tag(s, "DataArray", da->end, fd_end)) {
            const std::string name = lower(attr_or(*da, "name", ""));
            if (name == "timevalue" || name == "time") {
                const auto v = read_data_array(*da, s, 0, lay, file + " FieldData '" + name + "'");
                if (!v.empty()) r.time = v[0];
            }
        }
    }
    std::size_t pieces = 0;
    for (auto piece = next_tag(s, "Piece", 0, data_end); piece;
         piece = next_tag(s, "Piece", piece->end, data_end)) {
        const std::string where = file + " Piece " + std::to_string(pieces);
        const auto np = parse_number(attr_or(*piece, "numberofpoints", ""));
        if (!np || *np < 0) throw Error(where + ": NumberOfPoints missing or invalid");
        const auto n = static_cast<std::size_t>(*np);
        const std::size_t piece_end = std::min(s.find("</Piece>", piece->end), data_end);
        const auto points = next_tag(s, "Points", piece->end, piece_end);
        if (!points) throw Error(where + ": no <Points>");
        const auto pa = next_tag(s, "DataArray", points->end, piece_end);
        if (!pa) throw Error(where + ": <Points> without a DataArray");
        const auto nc = parse_number(attr_or(*pa, "numberofcomponents", "3"));
        const std::size_t ncomp = nc && *nc >= 1 ? static_cast<std::size_t>(*nc) : 3;
        const auto pos = read_data_array(*pa, s, n * ncomp, lay, where + " Points");
        std::map<std::string, std::vector<double>> fields;
        for (std::size_t c = 0; c < std::min<std::size_t>(ncomp, 3); ++c) {
            auto& f = fields[std::string(1, "xyz"[c])];
            for (std::size_t i = 0; i < n; ++i)
                f.push_back(pos[i * ncomp + c]);
        }
        if (const auto pd = next_tag(s, "PointData", points->end, piece_end); pd && !pd->self_closing) {
            const std::size_t pd_end = s.find("</PointData>", pd->end);
            for (auto da = next_tag(s, "DataArray", pd->end, pd_end); da;
                 da = next_tag(s, "DataArray", da->end, pd_end)) {
                const std::string name = lower(attr_or(*da, "name", ""));
                const auto c = parse_number(attr_or(*da, "numberofcomponents", "1"));
                const std::size_t comps = c && *c >= 1 ? static_cast<std::size_t>(*c) : 1;
                const auto v = read_data_array(*da, s, n * comps, lay, where + " PointData '" + name + "'");
                if (comps == 1) {
                    fields[name] = v;
                } else {
                    for (std::size_t k = 0; k < comps; ++k) {
                        auto& f = fields[name + ":" + std::to_string(k)];
                        for (std::size_t i = 0; i < n; ++i)
                            f.push_back(v[i * comps + k]);
                    }
                }
            }
        }
        for (auto& [name, v] : fields) {
            auto& dst = r.fields[name];
            if (pieces > 0 && dst.size() != r.n)
                throw Error(where + ": field '" + name + "' is not in every Piece");
            dst.insert(dst.end(), v.begin(), v.end());
        }
        r.n += n;
        ++pieces;
    }
    if (pieces == 0) throw Error(file + ": no <Piece> element");
    return {r};
}

// ---------------------------------------------------------------- Tecplot ASCII

bool starts_with_keyword(const std::string& t, const char* kw) {
    const std::size_t n = std::strlen(kw);
    if (t.size() < n || lower(t.substr(0, n)) != lower(std::string(kw))) return false;
    return t.size() == n || !std::isalnum(static_cast<unsigned char>(t[n]));
}

bool is_record_keyword(const std::string& t) {
    for (const char* kw :
         {"ZONE", "VARIABLES", "TITLE", "TEXT", "GEOMETRY", "FILETYPE", "DATASETAUXDATA", "VARAUXDATA"})
        if (starts_with_keyword(t, kw)) return true;
    return false;
}

/// Names of a VARIABLES record: quoted names, or names separated by commas or blanks.
std::vector<std::string> variable_names(const std::string& text) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false, any = false;
    for (char c : text) {
        if (c == '"') {
            if (quoted) {
                out.push_back(lower(trim(cur)));
                cur.clear();
                any = false;
            }
            quoted = !quoted;
        } else if (quoted) {
            cur += c;
        } else if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
            if (any) out.push_back(lower(trim(cur)));
            cur.clear();
            any = false;
        } else {
            cur += c;
            any = true;
        }
    }
    if (any) out.push_back(lower(trim(cur)));
    return out;
}

/// KEY=VALUE pairs of a ZONE record (keys upper-case; T's quoted value unquoted).
std::map<std::string, std::string> zone_attributes(const std::string& text) {
    std::map<std::string, std::string> out;
    std::size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ','))
            ++i;
        const std::size_t eq = text.find('=', i);
        if (eq == std::string::npos) break;
        std::string key = trim(text.substr(i, eq - i));
        std::transform(key.begin(), key.end(), key.begin(),
                       [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
        std::size_t v = eq + 1;
        while (v < text.size() && std::isspace(static_cast<unsigned char>(text[v])))
            ++v;
        std::string value;
        if (v < text.size() && text[v] == '"') {
            const std::size_t e = text.find('"', v + 1);
            value = text.substr(v + 1, (e == std::string::npos ? text.size() : e) - v - 1);
            i = e == std::string::npos ? text.size() : e + 1;
        } else if (v < text.size() && text[v] == '(') {
            const std::size_t e = text.find(')', v);
            value = text.substr(v + 1, (e == std::string::npos ? text.size() : e) - v - 1);
            i = e == std::string::npos ? text.size() : e + 1;
        } else {
            std::size_t e = v;
            while (e < text.size() && text[e] != ',' && !std::isspace(static_cast<unsigned char>(text[e])))
                ++e;
            value = text.substr(v, e - v);
            i = e;
        }
        out[key] = value;
    }
    return out;
}

std::vector<RawSnapshot> read_tecplot(const std::filesystem::path& path, const std::string& zone_filter) {
    const std::string text = read_text(path);
    const std::string file = "particle file '" + path.string() + "'";
    std::vector<std::string> lines;
    {
        std::istringstream in(text);
        for (std::string l; std::getline(in, l);)
            lines.push_back(l);
    }
    std::vector<std::string> vars;
    std::vector<RawSnapshot> out;
    std::size_t zones = 0;
    for (std::size_t li = 0; li < lines.size();) {
        const std::string t = trim(lines[li]);
        if (t.empty() || t[0] == '#') {
            ++li;
            continue;
        }
        if (starts_with_keyword(t, "VARIABLES")) {
            std::string rec = t.substr(t.find('=') == std::string::npos ? 9 : t.find('=') + 1);
            ++li;
            while (li < lines.size()) { // continuation lines of quoted names
                const std::string c = trim(lines[li]);
                if (c.empty() || c[0] != '"') break;
                rec += " " + c;
                ++li;
            }
            vars = variable_names(rec);
            continue;
        }
        if (!starts_with_keyword(t, "ZONE")) {
            if (is_record_keyword(t)) {
                ++li;
                continue;
            }
            throw Error(file + " line " + std::to_string(li + 1) + ": data outside a ZONE ('" +
                        t.substr(0, 40) + "')");
        }
        // ZONE record, possibly over several lines until the data (a line starting with a number).
        std::string rec = t.substr(4);
        const std::size_t zone_line = li + 1;
        ++li;
        while (li < lines.size()) {
            const std::string c = trim(lines[li]);
            if (c.empty()) {
                ++li;
                continue;
            }
            if (std::isdigit(static_cast<unsigned char>(c[0])) || c[0] == '-' || c[0] == '+' || c[0] == '.' ||
                is_record_keyword(c))
                break;
            rec += " " + c;
            ++li;
        }
        const auto za = zone_attributes(rec);
        const std::string title = za.count("T") ? trim(za.at("T")) : "";
        const std::string where = file + " zone " + std::to_string(zones) +
                                  (title.empty() ? "" : " '" + title + "'") + " (line " +
                                  std::to_string(zone_line) + ")";
        ++zones;
        if (vars.empty()) throw Error(where + ": no VARIABLES record before the zone");
        if (za.count("N") || za.count("NODES") ||
            (za.count("ZONETYPE") && lower(za.at("ZONETYPE")) != "ordered"))
            throw Error(where + ": finite-element zone; particle data are read from ordered (I) zones");
        auto count_of = [&](const char* k) -> std::size_t {
            if (!za.count(k)) return 1;
            const auto v = parse_number(za.at(k));
            if (!v || *v < 0 || *v != std::floor(*v))
                throw Error(where + ": " + std::string(k) + "=" + za.at(k) + " is not a count");
            return static_cast<std::size_t>(*v);
        };
        if (!za.count("I")) throw Error(where + ": no I= (point count)");
        const std::size_t n = count_of("I") * count_of("J") * count_of("K");
        std::string packing = za.count("DATAPACKING") ? za.at("DATAPACKING")
                              : za.count("F")         ? za.at("F")
                                                      : "POINT";
        packing = lower(packing);
        if (packing != "point" && packing != "block")
            throw Error(where + ": packing '" + packing + "', expected POINT or BLOCK");
        // The zone's numbers, up to the next record.
        std::vector<double> values;
        values.reserve(n * vars.size());
        for (; li < lines.size(); ++li) {
            const std::string c = trim(lines[li]);
            if (!c.empty() && is_record_keyword(c)) break;
            if (c.empty() || c[0] == '#') continue;
            std::istringstream in(c);
            for (std::string tok; in >> tok;) {
                const auto v = lower(tok) == "nan" ? std::optional<double>(std::nan("")) : parse_number(tok);
                if (!v)
                    throw Error(where + " line " + std::to_string(li + 1) + ": '" + tok +
                                "' is not a number");
                values.push_back(*v);
            }
        }
        const bool keep = zone_filter.empty() || title.find(zone_filter) != std::string::npos;
        if (!keep) continue;
        RawSnapshot r;
        r.source =
            path.string() + " zone " + std::to_string(zones - 1) + (title.empty() ? "" : " '" + title + "'");
        r.n = n;
        if (za.count("SOLUTIONTIME")) {
            const auto st = parse_number(za.at("SOLUTIONTIME"));
            if (!st) throw Error(where + ": SOLUTIONTIME=" + za.at("SOLUTIONTIME") + " is not a number");
            r.time = st;
        } else if (!title.empty()) {
            r.time = last_number(title);
        }
        const std::size_t nvar = vars.size();
        if (packing == "point") {
            if (values.size() != n * nvar)
                throw Error(where + ": " + std::to_string(values.size()) + " values, expected " +
                            std::to_string(n * nvar) + " (" + std::to_string(n) + " points x " +
                            std::to_string(nvar) + " variables, POINT packing)");
            for (std::size_t v = 0; v < nvar; ++v) {
                auto& f = r.fields[vars[v]];
                f.resize(n);
                for (std::size_t i = 0; i < n; ++i)
                    f[i] = values[i * nvar + v];
            }
        } else {
            // BLOCK: one variable after the other. A writer may declare variables it never writes (the
            // authors' dumps name psi without its block); only whole blocks are kept, and a partial block
            // or a field used later but absent is an error.
            if (values.size() % n != 0 || values.size() > n * nvar)
                throw Error(where + ": " + std::to_string(values.size()) + " values, expected " +
                            std::to_string(n * nvar) + " (" + std::to_string(n) + " points x " +
                            std::to_string(nvar) + " variables, BLOCK packing)");
            for (std::size_t v = 0; v < values.size() / std::max<std::size_t>(n, 1); ++v)
                r.fields[vars[v]].assign(values.begin() + static_cast<std::ptrdiff_t>(v * n),
                                         values.begin() + static_cast<std::ptrdiff_t>((v + 1) * n));
        }
        out.push_back(std::move(r));
    }
    if (zones == 0) throw Error(file + ": no ZONE record (not Tecplot ASCII)");
    if (out.empty()) throw Error(file + ": no zone title contains '" + zone_filter + "'");
    return out;
}

} // namespace

FieldSelection parse_field_selection(const std::string& text) {
    const auto eq = text.find('=');
    FieldSelection sel;
    if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size())
        throw Error("selection '" + text + "': expected name=value[,value...], e.g. zone=2");
    sel.name = lower(trim(text.substr(0, eq)));
    std::stringstream ss(text.substr(eq + 1));
    for (std::string item; std::getline(ss, item, ',');) {
        const auto v = parse_number(item);
        if (!v) throw Error("selection '" + text + "': '" + trim(item) + "' is not a number");
        sel.values.push_back(*v);
    }
    return sel;
}

std::string snapshot_format(const std::filesystem::path& path, const std::string& requested) {
    if (!requested.empty()) {
        const std::string f = lower(requested);
        if (f == "csv" || f == "vtp" || f == "tecplot") return f;
        throw Error("format '" + requested + "' for '" + path.string() + "', expected csv, vtp or tecplot");
    }
    const std::string ext = lower(path.extension().string());
    if (ext == ".csv" || ext == ".txt") return "csv";
    if (ext == ".vtp" || ext == ".vtu") return "vtp";
    if (ext == ".dat" || ext == ".plt" || ext == ".tec") return "tecplot";
    throw Error("particle file '" + path.string() + "': unknown format (extension '" + ext +
                "'); expected .csv, .vtp/.vtu or .dat/.plt/.tec, or name it with --format");
}

std::vector<ParticleSnapshot> read_particle_snapshots(const std::filesystem::path& path,
                                                      const SnapshotReadOptions& opt) {
    const std::string format = snapshot_format(path, opt.format);
    if (!std::filesystem::is_regular_file(path))
        throw Error("particle file '" + path.string() + "' does not exist");
    std::vector<RawSnapshot> raw = format == "csv"   ? read_csv(path)
                                   : format == "vtp" ? read_vtk_xml(path)
                                                     : read_tecplot(path, opt.zone);
    std::optional<double> file_time = opt.time;
    if (!file_time && std::isfinite(opt.name_time_scale))
        if (const auto v = last_number(path.stem().string())) file_time = opt.name_time_scale * *v;
    std::vector<ParticleSnapshot> out;
    for (RawSnapshot& r : raw) {
        ParticleSnapshot s;
        s.source = r.source;
        if (r.time)
            s.time = *r.time;
        else if (file_time && raw.size() == 1)
            s.time = *file_time;
        else
            throw Error("snapshot " + r.source + ": no time (expected " +
                        (format == "csv"   ? std::string("a t or time column")
                         : format == "vtp" ? std::string("a FieldData TimeValue array")
                                           : std::string("SOLUTIONTIME or a number in the zone title")) +
                        ", or give it with --time or --time-from-name)");
        const auto* xs = find_field(r, opt.x_name);
        const auto* ys = find_field(r, opt.y_name);
        if (!xs || !ys)
            throw Error("snapshot " + r.source + ": no field '" + (xs ? opt.y_name : opt.x_name) +
                        "' (fields: " + field_names(r) + ")");
        std::vector<const std::vector<double>*> sel_fields;
        for (const auto& sel : opt.select) {
            const auto* f = find_field(r, sel.name);
            if (!f)
                throw Error("snapshot " + r.source + ": selection field '" + sel.name +
                            "' not present (fields: " + field_names(r) + ")");
            sel_fields.push_back(f);
        }
        for (std::size_t i = 0; i < r.n; ++i) {
            bool keep = true;
            for (std::size_t k = 0; k < opt.select.size() && keep; ++k) {
                const double v = (*sel_fields[k])[i];
                keep = std::any_of(opt.select[k].values.begin(), opt.select[k].values.end(),
                                   [&](double w) { return v == w; });
            }
            if (!keep) continue;
            s.x.push_back((*xs)[i]);
            s.y.push_back((*ys)[i]);
        }
        out.push_back(std::move(s));
    }
    return out;
}

ProfileSeries profile_series_from_snapshots(const std::vector<ParticleSnapshot>& snaps,
                                            const ProfileFromParticlesOptions& opt) {
    if (!(opt.particle_dx > 0.0) || !std::isfinite(opt.particle_dx))
        throw Error("particle spacing --dx = " + fmt(opt.particle_dx) + " m, expected > 0");
    if (opt.flow_direction != 1 && opt.flow_direction != -1)
        throw Error("flow direction " + std::to_string(opt.flow_direction) + ", expected +1 or -1");
    if (snaps.empty()) throw Error("no particle snapshots to convert");
    const double bin_dx = opt.bin_dx > 0.0 ? opt.bin_dx : opt.particle_dx;
    const double max_gap = opt.max_gap >= 0.0 ? opt.max_gap : 2.0 * opt.particle_dx;
    double length = opt.length;
    for (std::size_t k = 0; k < snaps.size(); ++k) {
        const ParticleSnapshot& s = snaps[k];
        if (!std::isfinite(s.time))
            throw Error("snapshot " + s.source + ": time " + fmt(s.time) + " is not finite");
        if (k > 0 && !(s.time > snaps[k - 1].time))
            throw Error("snapshot " + s.source + " at t = " + fmt(s.time) + " s follows " +
                        snaps[k - 1].source + " at t = " + fmt(snaps[k - 1].time) +
                        " s: snapshots must be in increasing time order");
        if (s.x.empty())
            throw Error("snapshot " + s.source + ": no particles" + " (after the selection, if any)");
        for (std::size_t i = 0; i < s.x.size(); ++i)
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
                throw Error("snapshot " + s.source + ": particle " + std::to_string(i) + " at (" +
                            fmt(s.x[i]) + ", " + fmt(s.y[i]) + "): coordinates must be finite");
        if (opt.length <= 0.0)
            for (double x : s.x)
                length = std::max(length, x + 0.5 * opt.particle_dx);
    }
    const std::vector<double> grid = profile_grid(length, bin_dx);
    if (grid.empty())
        throw Error("profile grid of length " + fmt(length) + " m has no bin of " + fmt(bin_dx) + " m");
    ProfileSeries out;
    out.x = grid;
    out.source = "simulation";
    out.gate_x = opt.gate_x;
    out.flow_direction = opt.flow_direction;
    out.column_height = opt.column_height;
    out.column_length = opt.column_length;
    for (const ParticleSnapshot& s : snaps) {
        ParticleSet<2, double> set;
        for (std::size_t i = 0; i < s.x.size(); ++i)
            set.add(Vec<2, double>{s.x[i], s.y[i]}, 0.0, 0.0, static_cast<std::int64_t>(i));
        const SurfaceProfile p = surface_profile(set, bin_dx, grid.size(), opt.particle_dx, opt.gate_x,
                                                 opt.flow_direction, max_gap);
        out.t.push_back(s.time);
        out.h.insert(out.h.end(), p.h.begin(), p.h.end());
        out.front.push_back(p.front);
    }
    out.provenance["source_files"] =
        snaps.front().source + (snaps.size() > 1 ? " ... " + snaps.back().source : "");
    out.provenance["snapshots"] = std::to_string(snaps.size());
    out.provenance["dx"] = fmt(opt.particle_dx);
    out.provenance["definition"] =
        "h = bin mean of the silhouette of the particles' dx squares (granval profile); docs/formats.md";
    return out;
}

} // namespace granval::sph::io
