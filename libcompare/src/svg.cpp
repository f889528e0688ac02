#include "granval/compare/svg.hpp"

#include "granval/core/format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace granval::compare::svg {
namespace {

struct Range {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    void add(double v) {
        if (!std::isfinite(v)) return;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    void settle() {
        if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
        if (hi - lo <= 0.0) {
            const double pad = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
            lo -= pad, hi += pad;
        }
    }
};

// Calls run(i, j) for every maximal run [i, j) of indices below n for which known(k) holds.
template <class Known, class Run>
void for_each_known_run(std::size_t n, Known known, Run run) {
    std::size_t i = 0;
    while (i < n) {
        while (i < n && !known(i))
            ++i;
        std::size_t j = i;
        while (j < n && known(j))
            ++j;
        if (j > i) run(i, j);
        i = j;
    }
}

std::string coord(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
}

// The drawing area of a figure in pixels and the data range it shows; what Plot and Heatmap share.
struct Frame {
    double width, height, left, top, pw, ph; ///< px
    double x0, x1, y0, y1;                   ///< data
    [[nodiscard]] double sx(double v) const { return left + (v - x0) / (x1 - x0) * pw; }
    [[nodiscard]] double sy(double v) const { return top + ph - (v - y0) / (y1 - y0) * ph; }
};

// <svg ...> with a white background and the title centred over the drawing area.
void open_figure(std::ostream& o, const Frame& f, const std::string& id, const std::string& title) {
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"figure\""
      << (id.empty() ? "" : " data-figure=\"" + escape(id) + "\"") << " width=\"" << f.width << "\" height=\""
      << coord(f.height) << "\" viewBox=\"0 0 " << f.width << ' ' << coord(f.height)
      << "\" font-family=\"sans-serif\" font-size=\"11\" role=\"img\" aria-label=\"" << escape(title)
      << "\">\n";
    o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    if (!title.empty())
        o << "<text x=\"" << coord(f.left + f.pw / 2)
          << "\" y=\"20\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">" << escape(title)
          << "</text>\n";
}

// Tick labels, axis labels and the border of the drawing area.
void axes(std::ostream& o, const Frame& f, const std::vector<double>& xt, const std::vector<double>& yt,
          const std::string& x_label, const std::string& y_label) {
    o << "<g fill=\"#333\">\n";
    for (double t : xt)
        o << "<text x=\"" << coord(f.sx(t)) << "\" y=\"" << coord(f.top + f.ph + 15)
          << "\" text-anchor=\"middle\">" << format_number(t, 3) << "</text>\n";
    for (double t : yt)
        o << "<text x=\"" << coord(f.left - 6) << "\" y=\"" << coord(f.sy(t) + 4) << "\" text-anchor=\"end\">"
          << format_number(t, 3) << "</text>\n";
    o << "<text x=\"" << coord(f.left + f.pw / 2) << "\" y=\"" << coord(f.height - 10)
      << "\" text-anchor=\"middle\">" << escape(x_label) << "</text>\n";
    o << "<text transform=\"translate(14," << coord(f.top + f.ph / 2)
      << ") rotate(-90)\" text-anchor=\"middle\">" << escape(y_label) << "</text>\n</g>\n";
    o << "<rect x=\"" << coord(f.left) << "\" y=\"" << coord(f.top) << "\" width=\"" << coord(f.pw)
      << "\" height=\"" << coord(f.ph) << "\" fill=\"none\" stroke=\"#333\"/>\n";
}

} // namespace

std::string escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&#39;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

std::string format_number(double v, int significant) {
    if (!std::isfinite(v)) return std::isnan(v) ? "\u2014" : (v > 0 ? "inf" : "-inf");
    if (v == 0.0) return "0";
    const double a = std::abs(v);
    if (a >= 1e-3 && a < 1e6) return format_significant(v, significant);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*e", std::max(0, significant - 2), v);
    return buf;
}

std::string palette(std::size_t i) {
    static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};
    return colours[i % (sizeof colours / sizeof colours[0])];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
    std::vector<double> ticks;
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return ticks;
    const double raw = (hi - lo) / std::max(1, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * mag >= raw) {
            step = m * mag;
            break;
        }
    const double first = std::ceil(lo / step - 1e-9) * step;
    for (double t = first; t <= hi + 1e-9 * step; t += step)
        ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
    return ticks;
}

std::string Plot::render() const {
    Range rx, ry;
    for (const Line& l : lines) {
        for (double v : l.x)
            rx.add(v);
        for (double v : l.y)
            ry.add(v);
    }
    for (const Band& b : bands) {
        for (double v : b.x)
            rx.add(v);
        for (double v : b.lo)
            ry.add(v);
        for (double v : b.hi)
            ry.add(v);
    }
    rx.settle();
    ry.settle();
    const double x0 = x_min.value_or(rx.lo), x1 = x_max.value_or(rx.hi);
    double y0 = y_min.value_or(ry.lo), y1 = y_max.value_or(ry.hi);
    if (!y_max) y1 += 0.05 * (y1 - y0);
    const double left = 64, right = 16, top = title.empty() ? 16 : 34, bottom = 48;
    const double pw = width - left - right, ph = height - top - bottom;
    const Frame f{width, height, left, top, pw, ph, x0, x1, y0, y1};
    auto sx = [&](double v) { return f.sx(v); };
    auto sy = [&](double v) { return f.sy(v); };

    std::ostringstream o;
    open_figure(o, f, id, title);
    o << "<defs><clipPath id=\"clip-" << escape(id) << "\"><rect x=\"" << coord(left) << "\" y=\""
      << coord(top) << "\" width=\"" << coord(pw) << "\" height=\"" << coord(ph)
      << "\"/></clipPath></defs>\n";
    // Grid lines at the ticks.
    o << "<g stroke=\"#e5e5e5\" stroke-width=\"1\">\n";
    const auto xt = nice_ticks(x0, x1, 6), yt = nice_ticks(y0, y1, 5);
    for (double t : xt)
        o << "<line x1=\"" << coord(sx(t)) << "\" y1=\"" << coord(top) << "\" x2=\"" << coord(sx(t))
          << "\" y2=\"" << coord(top + ph) << "\"/>\n";
    for (double t : yt)
        o << "<line x1=\"" << coord(left) << "\" y1=\"" << coord(sy(t)) << "\" x2=\"" << coord(left + pw)
          << "\" y2=\"" << coord(sy(t)) << "\"/>\n";
    o << "</g>\n";
    axes(o, f, xt, yt, x_label, y_label);
    // Data, clipped to the axes.
    o << "<g clip-path=\"url(#clip-" << escape(id) << ")\">\n";
    for (const Band& b : bands) // one polygon per run of known samples: hi forwards, lo backwards
        for_each_known_run(
            std::min({b.x.size(), b.lo.size(), b.hi.size()}),
            [&](std::size_t k) { return std::isfinite(b.lo[k]) && std::isfinite(b.hi[k]); },
            [&](std::size_t i, std::size_t j) {
                if (j < i + 2) return;
                o << "<polygon class=\"band\" fill=\"" << b.color
                  << "\" fill-opacity=\"0.25\" stroke=\"none\" points=\"";
                for (std::size_t k = i; k < j; ++k)
                    o << coord(sx(b.x[k])) << ',' << coord(sy(b.hi[k])) << ' ';
                for (std::size_t k = j; k-- > i;)
                    o << coord(sx(b.x[k])) << ',' << coord(sy(b.lo[k])) << ' ';
                o << "\"/>\n";
            });
    for (const Line& l : lines) // one polyline per run of known points
        for_each_known_run(
            std::min(l.x.size(), l.y.size()),
            [&](std::size_t k) { return std::isfinite(l.x[k]) && std::isfinite(l.y[k]); },
            [&](std::size_t i, std::size_t j) {
                o << "<polyline class=\"series\" fill=\"none\" stroke=\"" << l.color << "\" stroke-width=\""
                  << l.width << '"' << (l.dashed ? " stroke-dasharray=\"6,4\"" : "") << " points=\"";
                for (std::size_t k = i; k < j; ++k)
                    o << coord(sx(l.x[k])) << ',' << coord(sy(l.y[k])) << ' ';
                if (j == i + 1)
                    o << coord(sx(l.x[i]) + 1) << ',' << coord(sy(l.y[i])); // a lone point stays visible
                o << "\"/>\n";
            });
    o << "</g>\n";
    // Legend inside the axes, in the corner the plot asks for.
    std::vector<std::pair<std::string, std::string>> entries; // label, swatch markup
    for (const Band& b : bands)
        if (!b.label.empty())
            entries.emplace_back(b.label, "<rect width=\"18\" height=\"8\" y=\"-6\" fill=\"" + b.color +
                                              "\" fill-opacity=\"0.3\"/>");
    for (const Line& l : lines)
        if (!l.label.empty())
            entries.emplace_back(l.label, "<line x1=\"0\" y1=\"-2\" x2=\"18\" y2=\"-2\" stroke=\"" + l.color +
                                              "\" stroke-width=\"2\"" +
                                              (l.dashed ? " stroke-dasharray=\"5,3\"" : "") + "/>");
    if (!entries.empty()) {
        std::size_t longest = 0;
        for (const auto& e : entries)
            longest = std::max(longest, e.first.size());
        const double lw = 34.0 + 6.5 * static_cast<double>(longest);
        const double lh = 6.0 + 14.0 * static_cast<double>(entries.size());
        const double lx = legend == Corner::top_left ? left + 6 : left + pw - lw - 6;
        const double ly = legend == Corner::bottom_right ? top + ph - lh - 6 : top + 6;
        o << "<g class=\"legend\" transform=\"translate(" << coord(lx) << ',' << coord(ly) << ")\">\n";
        o << "<rect width=\"" << coord(lw) << "\" height=\"" << coord(lh)
          << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#bbb\"/>\n";
        for (std::size_t i = 0; i < entries.size(); ++i) {
            o << "<g transform=\"translate(6," << coord(14.0 * static_cast<double>(i) + 15) << ")\">"
              << entries[i].second << "<text x=\"24\" y=\"2\">" << escape(entries[i].first)
              << "</text></g>\n";
        }
        o << "</g>\n";
    }
    o << "</svg>\n";
    return o.str();
}

namespace {

// Linear interpolation between colour stops at evenly spaced positions of [0, 1].
std::string colour_at(double u, const std::vector<std::array<int, 3>>& stops) {
    u = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0);
    const double f = u * static_cast<double>(stops.size() - 1);
    const auto k = std::min(stops.size() - 2, static_cast<std::size_t>(f));
    const double w = f - static_cast<double>(k);
    char buf[8];
    int c[3];
    for (int i = 0; i < 3; ++i)
        c[i] = static_cast<int>(std::lround((1.0 - w) * stops[k][static_cast<std::size_t>(i)] +
                                            w * stops[k + 1][static_cast<std::size_t>(i)]));
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
    return buf;
}

const std::vector<std::array<int, 3>> kSequential{
    {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
const std::vector<std::array<int, 3>> kDiverging{{33, 102, 172}, {247, 247, 247}, {178, 24, 43}};

} // namespace

std::string Heatmap::render() const {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double v : value)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
    if (diverging) { // symmetric, so 0 is white even when the field is all 0
        hi = std::max(std::abs(lo), std::abs(hi));
        if (!(hi > 0.0)) hi = 1.0;
        lo = -hi;
    }
    lo = min.value_or(lo);
    hi = max.value_or(hi);
    if (!(hi > lo)) hi = lo + 1.0;
    const auto& stops = diverging ? kDiverging : kSequential;
    const double left = 64, right = 84, top = title.empty() ? 16 : 34, bottom = 48;
    const double pw = width - left - right;
    const double cw = pw / static_cast<double>(std::max<std::size_t>(1, nx));
    const double ph = std::max(60.0, cw * static_cast<double>(ny));
    const double ch = ph / static_cast<double>(std::max<std::size_t>(1, ny));
    const double height = top + ph + bottom;
    const double x1 = x0 + cell * static_cast<double>(nx), y1 = y0 + cell * static_cast<double>(ny);
    const Frame f{width, height, left, top, pw, ph, x0, x1, y0, y1};
    std::ostringstream o;
    open_figure(o, f, id, title);
    o << "<g class=\"cells\" shape-rendering=\"crispEdges\">\n";
    for (std::size_t iy = 0; iy < ny; ++iy)
        for (std::size_t ix = 0; ix < nx; ++ix) {
            const double v = value[iy * nx + ix];
            if (!std::isfinite(v)) continue;
            o << "<rect x=\"" << coord(left + cw * static_cast<double>(ix)) << "\" y=\""
              << coord(top + ph - ch * static_cast<double>(iy + 1)) << "\" width=\"" << coord(cw + 0.5)
              << "\" height=\"" << coord(ch + 0.5) << "\" fill=\"" << colour_at((v - lo) / (hi - lo), stops)
              << "\"/>\n";
        }
    o << "</g>\n";
    axes(o, f, nice_ticks(x0, x1, 6), nice_ticks(y0, y1, 4), x_label, y_label);
    // Colour bar: 20 steps from lo (bottom) to hi (top).
    const double bx = left + pw + 14, bw = 14;
    o << "<g class=\"colourbar\">\n";
    for (int k = 0; k < 20; ++k)
        o << "<rect x=\"" << coord(bx) << "\" y=\"" << coord(top + ph * (1.0 - (k + 1) / 20.0))
          << "\" width=\"" << bw << "\" height=\"" << coord(ph / 20.0 + 0.5) << "\" fill=\""
          << colour_at((k + 0.5) / 20.0, stops) << "\"/>\n";
    o << "<text x=\"" << coord(bx + bw + 4) << "\" y=\"" << coord(top + 8) << "\">" << format_number(hi, 3)
      << "</text>\n";
    o << "<text x=\"" << coord(bx + bw + 4) << "\" y=\"" << coord(top + ph) << "\">" << format_number(lo, 3)
      << "</text>\n";
    o << "<text x=\"" << coord(bx + bw + 4) << "\" y=\"" << coord(top + ph / 2 + 4) << "\">" << escape(unit)
      << "</text>\n";
    o << "</g>\n</svg>\n";
    return o.str();
}

} // namespace granval::compare::svg
