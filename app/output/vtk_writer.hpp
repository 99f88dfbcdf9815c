#pragma once
// A ParaView time series of one run (docs/output.md, "--vtk"): the girder's deformed axis,
// the piers and cap beams, and a box per car body, as ASCII VTK XML UnstructuredGrid files
// (one .vtu per kept output row) listed in a .pvd collection with their times.

#include <array>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "app/run/simulation.hpp"

namespace monovbi {

struct VtkOptions {
  std::filesystem::path dir;  ///< written into: series.pvd and frame_NNNNNN.vtu
  int every = 20;             ///< keep output rows 0, every, 2·every, …
  double scale = 100.0;       ///< the drawn geometry moves by scale × the displacement
};

class VtkSeries {
 public:
  /// Reads the structure's geometry and readings from `simulation`, which must outlive this.
  VtkSeries(const Simulation& simulation, VtkOptions options);

  /// One output state, in order (an Observer's arguments): rows the stride keeps are stored.
  void observe(double t, const Vector& u);
  /// Writes the kept frames and the collection; returns the collection's path.
  std::filesystem::path write() const;
  [[nodiscard]] std::size_t frames() const { return frames_.size(); }

 private:
  /// A point of the structure at rest and its displacement as three readings (global x, y, z).
  struct StructurePoint {
    Eigen::Vector3d rest;
    std::array<std::vector<std::pair<Index, double>>, 3> reading;
  };
  /// A car body: its station behind the train's head, height above the girder's axis, the
  /// box's size, and its unknowns (system indices, −1 none).
  struct CarBody {
    double offset = 0.0, height = 0.0;
    Eigen::Vector3d size{1.0, 1.0, 1.0};
    Index vertical = -1, lateral = -1;
  };
  struct Frame {
    std::size_t row;
    double t;
    std::vector<Eigen::Vector3d> structure;       // displacement per structure point, m
    std::vector<std::pair<double, double>> cars;  // (uy, uz) per car body, track frame, m
  };
  void add_girder();
  void add_piers();
  void add_cars();
  void write_frame(const Frame& frame, std::ostream& out) const;

  const Simulation& simulation_;
  VtkOptions options_;
  std::vector<StructurePoint> points_;
  std::vector<std::vector<std::size_t>> lines_;  // polylines over points_
  std::vector<int> line_part_;                   // 0 girder, 1 pier or cap beam
  std::vector<CarBody> cars_;
  std::size_t next_row_ = 0;
  std::vector<Frame> frames_;
};

}  // namespace monovbi
