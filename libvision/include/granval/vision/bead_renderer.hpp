#pragma once
// Discrete beads for bead-level synthetic footage (`granval render --grains D_px`, docs/vision.md,
// "Bead-level footage"). Beads are discs of one diameter D (m) in the tank plane, placed either
//   - in a hexagonal packing fixed to the tank under a profile h(x, t): layer l has its centres at
//     y = D / 2 + l * 0.9 D, x spaced 1.04 D (odd layers shifted by half a spacing), each centre jittered by
//     a few per cent of D; a bead is drawn where its centre lies at least D / 6 below h at its x and a bead
//     of the layer below supports it (none floats); upper layers slide downstream with the flow; or
//   - at the centres of a simulation's grain particles (particles.h5), interpolated in time between outputs;
// plus a few beads rolling on the floor ahead of the front. The truth of such footage is the upper envelope
// of the beads drawn (bead_envelope), not the profile they were packed under.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace granval::vision {

struct Bead {
    double x = 0, y = 0;  ///< m, centre in the tank plane (y above the floor)
    double r = 0;         ///< m
    double shade = 1;     ///< brightness factor of this bead (0.8 .. 1.2)
    double spin = 0;      ///< rad, rotation of its texture (rolling beads)
    std::uint32_t id = 0; ///< texture seed
};

/// Grain particle centres at the output times of a run, in one order per output.
struct ParticleFrames {
    std::vector<double> t;                 ///< s, simulation time, increasing
    std::vector<std::vector<double>> x, y; ///< m, per output
};

/// Reads set `set` ("soil" for granval's granular runs) of DIR/particles.h5 (docs/formats.md): the position
/// of each /snapshots/NNNNNN/<set> and the snapshot's time attribute. Throws granval::Error naming the file
/// and the snapshot when the set is missing, empty, or the times do not increase.
ParticleFrames read_particle_frames(const std::filesystem::path& particles_h5, const std::string& set);

struct BeadPacking {
    double diameter = 0.004; ///< m
    int flow_direction = 1;
    double wall_x = 0.0; ///< m, the end wall: no bead reaches past it
    unsigned seed = 1;
};

/// Beads packed under h between x_min and x_max (m). slide: m, how far the upper layers have moved
/// downstream (the top of the packing moves by slide, the floor layer not at all); face: m, while finite no
/// bead reaches downstream of it (the gate before the release).
void beads_under_profile(const std::function<double(double)>& h, double x_min, double x_max, double slide,
                         double face, double column_height, const BeadPacking& packing,
                         std::vector<Bead>& out);

/// Beads at the particle centres at time t (linear in time between outputs with equal particle counts,
/// the nearest output otherwise), shifted up so that the lowest particle of the first output sits on the
/// floor.
void beads_from_particles(const ParticleFrames& particles, double t, const BeadPacking& packing,
                          std::vector<Bead>& out);

/// `count` beads rolling on the floor ahead of a front at x = front (m) that has travelled `travelled` m
/// from the gate: the k-th at (2.2 + 1.8 k) D ahead, each spun by its path length over its radius. None
/// before the front has moved two beads.
void rolling_beads(double front, double travelled, int count, const BeadPacking& packing,
                   std::vector<Bead>& out);

/// Upper envelope of the beads on the grid x0 + i dx, i < n: the highest bead top over each x, 0 where no
/// bead is above it.
void bead_envelope(const std::vector<Bead>& beads, double x0, double dx, std::size_t n,
                   std::vector<double>& h);

/// Beads binned on a square grid of cells of one bead diameter, for lookups by point.
class BeadIndex {
public:
    BeadIndex(const std::vector<Bead>& beads, double cell);
    /// The bead whose edge is farthest outside-in from (x, y) (largest r - distance), and that depth (m;
    /// < 0 when no bead covers the point, -inf when none is near).
    [[nodiscard]] const Bead* covering(double x, double y, double& depth) const;

private:
    const std::vector<Bead>* beads_;
    double cell_, x0_ = 0, y0_ = 0;
    int nx_ = 0, ny_ = 0;
    std::vector<std::vector<std::uint32_t>> bins_;
};

} // namespace granval::vision
