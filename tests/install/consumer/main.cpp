// A lab's own tool built against an installed granval: hashes a file as libvision's provenance does and
// evaluates an SPH kernel from libsph's headers.
#include "granval/core/format.hpp"
#include "granval/sph/base/kernels.hpp"
#include "granval/vision/video_source.hpp"

#include <iostream>

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    const granval::sph::WendlandC2<2, double> w{0.01};
    std::cout << granval::vision::content_hash(argv[1]) << " W(0) " << granval::format_real(w.W(0.0)) << "\n";
    return 0;
}
