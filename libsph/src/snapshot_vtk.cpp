// Particle snapshots from VTK XML PolyData / UnstructuredGrid (ascii, base64, appended)
// (particle_snapshots.hpp; what the readers share is in snapshot_readers.hpp).
#include "granval/core/error.hpp"
#include "snapshot_readers.hpp"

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

namespace granval::sph::io::detail {
namespace {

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

} // namespace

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

} // namespace granval::sph::io::detail
