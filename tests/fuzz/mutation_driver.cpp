// A bounded mutation fuzzer for machines without libFuzzer: it runs a harness's LLVMFuzzerTestOneInput on
// its seed corpus, then on mutants of it (bit flips, byte inserts and deletes, repeated chunks, splices of
// tokens from other seeds, numbers replaced with 0, -1, inf, nan, 1e308, huge digit strings), for a number
// of executions or seconds. Deterministic for a given --seed.
//
//   fuzz_case --corpus DIR [--runs N] [--seconds S] [--seed K] [--crash-dir DIR]   mutate the corpus
//   fuzz_case FILE...                                                               replay files once
//
// A finding (an exception other than granval::Error, or a fatal signal) writes the input to
// CRASH_DIR/crash-<harness>-<n>.txt, prints it, and exits 1. The last line printed reports the executions.
#include "fuzz_harness.hpp"
#include "granval/core/error.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The input being run, for the fatal-signal handler (async-signal-safe: write(2) only).
std::string g_current;
std::string g_crash_path = "crash-input.txt";

extern "C" void on_fatal_signal(int sig) {
    const int fd = ::open(g_crash_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        [[maybe_unused]] const auto n = ::write(fd, g_current.data(), g_current.size());
        ::close(fd);
    }
    const char msg[] = "fuzz: fatal signal; the input is in the crash file\n";
    [[maybe_unused]] const auto m = ::write(2, msg, sizeof msg - 1);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream b;
    b << in.rdbuf();
    return b.str();
}

// Runs one input; false on a finding (described on stderr).
bool run_one(const std::string& input) {
    g_current = input;
    try {
        LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
    } catch (const granval::Error&) {
        // a named refusal that escaped the harness is still a refusal
    } catch (const std::exception& e) {
        std::cerr << "fuzz: finding: an exception other than granval::Error: " << e.what() << "\n";
        return false;
    } catch (...) {
        std::cerr << "fuzz: finding: a non-standard exception\n";
        return false;
    }
    return true;
}

// Tokens: runs of letters, digits and signs, or single punctuation characters.
std::vector<std::string> tokens_of(const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : s) {
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' || c == '+') {
            cur += c;
        } else {
            if (!cur.empty()) out.push_back(cur), cur.clear();
            if (!std::isspace(static_cast<unsigned char>(c))) out.emplace_back(1, c);
        }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
}

class Mutator {
public:
    Mutator(std::uint64_t seed, const std::vector<std::string>& corpus) : rng_(seed) {
        for (const auto& s : corpus)
            for (auto& t : tokens_of(s))
                tokens_.push_back(std::move(t));
        if (tokens_.empty()) tokens_.emplace_back("0");
    }

    std::string mutate(std::string s) {
        const int n = 1 + static_cast<int>(pick(4));
        for (int i = 0; i < n; ++i)
            once(s);
        if (s.size() > 65536) s.resize(65536);
        return s;
    }

private:
    std::size_t pick(std::size_t n) {
        return n ? std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_) : 0;
    }

    // The span of the number starting at or after position p (digits, sign, point, exponent); npos if none.
    std::pair<std::size_t, std::size_t> number_at(const std::string& s, std::size_t p) const {
        std::size_t b = s.find_first_of("0123456789", p);
        if (b == std::string::npos) return {std::string::npos, 0};
        while (b > 0 && std::strchr("+-.", s[b - 1]))
            --b;
        std::size_t e = b;
        while (e < s.size() && (std::isdigit(static_cast<unsigned char>(s[e])) || std::strchr("+-.eE", s[e])))
            ++e;
        return {b, e - b};
    }

    void once(std::string& s) {
        static const char* const specials[] = {"0",          "-1",
                                               "1e308",      "-1e308",
                                               "inf",        "-inf",
                                               "nan",        "1e-308",
                                               "4294967296", "9223372036854775808",
                                               "-0",         "99999999999999999999999999999999999999",
                                               "1e99999",    "0x10"};
        const std::size_t at = pick(s.size() + 1);
        switch (pick(8)) {
        case 0: // bit flip
            if (!s.empty()) s[at % s.size()] = static_cast<char>(s[at % s.size()] ^ (1 << pick(8)));
            break;
        case 1: // byte insert (printable mostly, sometimes any byte)
            s.insert(at, 1, pick(4) ? static_cast<char>(32 + pick(95)) : static_cast<char>(pick(256)));
            break;
        case 2: // delete a run
            if (!s.empty()) s.erase(at % s.size(), 1 + pick(std::min<std::size_t>(16, s.size())));
            break;
        case 3: { // repeat a chunk
            if (s.empty()) break;
            const std::size_t b = at % s.size(), len = 1 + pick(std::min<std::size_t>(64, s.size() - b));
            s.insert(pick(s.size() + 1), s.substr(b, len));
            break;
        }
        case 4: // splice a token of the corpus
            s.insert(at, tokens_[pick(tokens_.size())] + (pick(2) ? " " : ""));
            break;
        case 5:
        case 6: { // replace a number with a special value
            const auto [b, len] = number_at(s, at == s.size() ? 0 : at);
            if (b == std::string::npos) break;
            s.replace(b, len, specials[pick(std::size(specials))]);
            break;
        }
        default: { // swap two lines
            std::vector<std::string> lines;
            std::istringstream in(s);
            for (std::string l; std::getline(in, l);)
                lines.push_back(l);
            if (lines.size() < 2) break;
            std::swap(lines[pick(lines.size())], lines[pick(lines.size())]);
            s.clear();
            for (const auto& l : lines)
                s += l + "\n";
            break;
        }
        }
    }

    std::mt19937_64 rng_;
    std::vector<std::string> tokens_;
};

} // namespace

int main(int argc, char** argv) {
    fs::path corpus_dir, crash_dir = ".";
    long long runs = 100000;
    double seconds = 0;
    std::uint64_t seed = 1;
    std::vector<fs::path> replay;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::cerr << "fuzz: " << a << " needs a value\n";
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--corpus")
            corpus_dir = value();
        else if (a == "--runs")
            runs = std::stoll(value());
        else if (a == "--seconds")
            seconds = std::stod(value());
        else if (a == "--seed")
            seed = std::stoull(value());
        else if (a == "--crash-dir")
            crash_dir = value();
        else
            replay.emplace_back(a);
    }
    const std::string harness = fs::path(argv[0]).filename().string();
    g_crash_path = (crash_dir / ("crash-" + harness + ".txt")).string();
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
        std::signal(sig, on_fatal_signal);

    if (corpus_dir.empty()) { // replay
        for (const auto& p : replay) {
            if (!run_one(read_file(p))) {
                std::cerr << "fuzz: finding on '" << p.string() << "'\n";
                return 1;
            }
        }
        std::cout << "fuzz " << harness << ": " << replay.size() << " inputs replayed, no finding\n";
        return 0;
    }
    std::vector<std::string> corpus;
    for (const auto& e : fs::directory_iterator(corpus_dir))
        if (e.is_regular_file()) corpus.push_back(read_file(e.path()));
    if (corpus.empty()) {
        std::cerr << "fuzz: corpus '" << corpus_dir.string() << "' holds no files\n";
        return 2;
    }
    std::sort(corpus.begin(), corpus.end()); // directory order differs between machines
    Mutator mutator(seed, corpus);
    std::mt19937_64 choose(seed ^ 0x9e3779b97f4a7c15ULL);
    const auto start = std::chrono::steady_clock::now();
    long long done = 0;
    const auto finding = [&](const std::string& input) {
        std::ofstream(g_crash_path, std::ios::binary) << input;
        std::cerr << "fuzz " << harness << ": finding after " << done << " executions; input written to "
                  << g_crash_path << ":\n"
                  << input << "\n";
        return 1;
    };
    for (const auto& s : corpus) {
        if (!run_one(s)) return finding(s);
        ++done;
    }
    std::string last; // half of the mutants mutate the previous one further (walks away from the seeds)
    for (; done < runs; ++done) {
        if (seconds > 0 && (done & 63) == 0 &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > seconds)
            break;
        const bool walk = !last.empty() && (choose() & 1) && (done & 15) != 0;
        last = mutator.mutate(
            walk ? last : corpus[std::uniform_int_distribution<std::size_t>(0, corpus.size() - 1)(choose)]);
        if (!run_one(last)) return finding(last);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "fuzz " << harness << ": " << done << " executions in " << wall << " s, no finding (seed "
              << seed << ")\n";
    return 0;
}
