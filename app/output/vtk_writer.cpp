#include "app/output/vtk_writer.hpp"
#include "app/output/output_file.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "model/vehicle/monorail.hpp"

namespace monovbi {
namespace {

constexpr int kVtkHexahedron = 12, kVtkPolyLine = 4;
constexpr int kPartGirder = 0, kPartPier = 1, kPartCar = 2;
// m: the box the body's inertias are estimated from is 3.74 m high (docs/provenance.md).
constexpr double kBodyBoxHeight = 3.74;

double apply(const std::vector<std::pair<Index, double>>& weights, const Vector& x) {
  double sum = 0.0;
  for (auto [i, w] : weights) sum += w * x[i];
  return sum;
}

/// The level frame at an alignment point: the tangent made level, the level lateral (+y,
/// left of travel) and the global vertical.
struct LevelFrame {
  Eigen::Vector3d along, lateral, up;
};

LevelFrame level_frame(const AlignmentPoint& p) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d along = p.tangent();
  along.z() = 0.0;
  along.normalize();
  return {along, up.cross(along), up};
}

/// The alignment point at station s, continued along the end tangents off the bridge (the
/// rigid approach track before it and after it).
AlignmentPoint point_at(const Alignment& alignment, double s) {
  const double on = std::clamp(s, 0.0, alignment.length());
  AlignmentPoint p = alignment.at(on);
  p.position += (s - on) * p.tangent();
  return p;
}

}  // namespace

VtkSeries::VtkSeries(const Simulation& simulation, VtkOptions options)
    : simulation_(simulation), options_(std::move(options)) {
  if (options_.every < 1) throw std::invalid_argument("VtkSeries: every must be at least 1");
  add_girder();
  add_piers();
  add_cars();
}

void VtkSeries::add_girder() {
  const Bridge& bridge = simulation_.system().bridge();
  const int per_span = bridge.elements_per_span();
  const SectionPoint along{0.0, 0.0, 0.0, 0.0, 1.0};  // the element's axis
  for (int span = 0; span < bridge.span_count(); ++span) {
    const double start = bridge.span_start(span), length = bridge.span_start(span + 1) - start;
    std::vector<std::size_t> line;
    for (int node = 0; node <= per_span; ++node) {
      // Just inside the span at its ends: each simply supported span has its own end nodes.
      const double inset = 1e-9 * length * (node == 0 ? 1.0 : node == per_span ? -1.0 : 0.0);
      const double s = start + length * node / per_span + inset;
      const LevelFrame frame = level_frame(bridge.alignment().at(s));
      const auto along_reading = simulation_.bridge_reading(bridge.interpolate(s, along));
      const auto lateral = simulation_.bridge_reading(bridge.interpolate(s, AxisDirection::lateral));
      const auto vertical = simulation_.bridge_reading(bridge.interpolate(s, AxisDirection::vertical));
      // Global x, y, z components of u_along·along + u_lateral·lateral + u_vertical·up.
      StructurePoint point{bridge.alignment().at(s).position, {}};
      for (int c = 0; c < 3; ++c) {
        for (auto [i, w] : along_reading) point.reading[c].push_back({i, w * frame.along[c]});
        for (auto [i, w] : lateral) point.reading[c].push_back({i, w * frame.lateral[c]});
        for (auto [i, w] : vertical) point.reading[c].push_back({i, w * frame.up[c]});
      }
      line.push_back(points_.size());
      points_.push_back(std::move(point));
    }
    lines_.push_back(std::move(line));
    line_part_.push_back(kPartGirder);
  }
}

void VtkSeries::add_piers() {
  const Bridge& bridge = simulation_.system().bridge();
  const SupportSpec& supports = simulation_.scenario().bridge.supports;
  if (!supports.piers) return;
  const auto reading_at = [&](int line, SupportLocation where, const LevelFrame& frame) {
    std::array<std::vector<std::pair<Index, double>>, 3> reading;
    const std::array<Eigen::Vector3d, 3> axes{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                              Eigen::Vector3d::UnitZ()};
    const std::array<Eigen::Vector3d, 3> global{frame.along, frame.lateral, frame.up};
    for (int a = 0; a < 3; ++a) {
      const auto weights = simulation_.bridge_reading(bridge.support_reading(line, where, Eigen::Vector3d::Zero(), axes[a]));
      for (int c = 0; c < 3; ++c)
        for (auto [i, w] : weights) reading[c].push_back({i, w * global[a][c]});
    }
    return reading;
  };
  for (int line = 1; line < bridge.span_count(); ++line) {
    const AlignmentPoint at = bridge.alignment().at(bridge.span_start(line));
    const LevelFrame frame = level_frame(at);
    const Eigen::Vector3d top = at.position - supports.bearing_offset * frame.up;
    const std::size_t base_index = points_.size();
    points_.push_back({top - supports.pier.height * frame.up, {}});  // fixed at its base
    const std::size_t top_index = points_.size();
    points_.push_back({top, reading_at(line, SupportLocation::pier_top, frame)});
    lines_.push_back({base_index, top_index});
    line_part_.push_back(kPartPier);
    if (supports.pier.cap_length <= 0.0) continue;
    const Eigen::Vector3d half = 0.5 * supports.pier.cap_length * frame.lateral;
    points_.push_back({top - half, reading_at(line, SupportLocation::cap_end_inside, frame)});
    points_.push_back({top + half, reading_at(line, SupportLocation::cap_end_outside, frame)});
    lines_.push_back({points_.size() - 2, top_index, points_.size() - 1});
    line_part_.push_back(kPartPier);
  }
}

void VtkSeries::add_cars() {
  const VehicleModel& vehicle = simulation_.system().vehicle();
  const Index v0 = simulation_.system().vehicle_begin();
  const bool monorail = simulation_.scenario().vehicle.type == VehicleType::monorail;
  const std::vector<MonorailCarParameters> parameters =
      monorail ? monorail_cars(simulation_.scenario().vehicle) : std::vector<MonorailCarParameters>{};
  for (std::size_t k = 0; k < vehicle.bodies.size(); ++k) {
    const VehicleBody& body = vehicle.bodies[k];
    CarBody car;
    car.vertical = body.vertical < 0 ? -1 : v0 + body.vertical;
    car.lateral = body.lateral < 0 ? -1 : v0 + body.lateral;
    // A monorail body's station and height are those of its curving body (its first unknown
    // is the body's lateral one); a validation vehicle's body rides on its single contact.
    for (const CurvingBody& curving : vehicle.curving_bodies)
      if (curving.first_unknown == body.lateral) car.offset = curving.offset, car.height = curving.height;
    if (k < parameters.size()) car.size = Eigen::Vector3d(parameters[k].length, parameters[k].width, kBodyBoxHeight);
    cars_.push_back(car);
  }
}

void VtkSeries::observe(double t, const Vector& u) {
  const std::size_t row = next_row_++;
  if (row % static_cast<std::size_t>(options_.every) != 0) return;
  Frame frame{row, t, {}, {}};
  frame.structure.reserve(points_.size());
  for (const StructurePoint& point : points_)
    frame.structure.emplace_back(apply(point.reading[0], u), apply(point.reading[1], u), apply(point.reading[2], u));
  for (const CarBody& car : cars_)
    frame.cars.emplace_back(car.lateral < 0 ? 0.0 : u[car.lateral], car.vertical < 0 ? 0.0 : u[car.vertical]);
  frames_.push_back(std::move(frame));
}

void VtkSeries::write_frame(const Frame& frame, std::ostream& out) const {
  std::vector<Eigen::Vector3d> positions, displacements;
  std::vector<std::vector<std::size_t>> cells;
  std::vector<int> types, parts;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    positions.push_back(points_[i].rest + options_.scale * frame.structure[i]);
    displacements.push_back(frame.structure[i]);
  }
  for (std::size_t j = 0; j < lines_.size(); ++j) {
    cells.push_back(lines_[j]);
    types.push_back(kVtkPolyLine);
    parts.push_back(line_part_[j]);
  }
  const Alignment& alignment = simulation_.system().bridge().alignment();
  for (std::size_t k = 0; k < cars_.size(); ++k) {
    const CarBody& car = cars_[k];
    const AlignmentPoint p = point_at(alignment, simulation_.system().vehicle().motion.station(frame.t) - car.offset);
    const auto [uy, uz] = frame.cars[k];
    const Eigen::Vector3d displacement = uy * p.lateral() + uz * p.normal();
    const Eigen::Vector3d centre = p.position + car.height * p.normal() + options_.scale * displacement;
    std::vector<std::size_t> box;
    // VTK's hexahedron order: the bottom face counter-clockwise, then the top face above it.
    constexpr std::array<std::pair<double, double>, 4> corners{{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}};
    for (const double dz : {-0.5, 0.5})
      for (const auto& [dx, dy] : corners) {
        box.push_back(positions.size());
        positions.push_back(centre + dx * car.size.x() * p.tangent() + dy * car.size.y() * p.lateral() +
                            dz * car.size.z() * p.normal());
        displacements.push_back(displacement);
      }
    cells.push_back(std::move(box));
    types.push_back(kVtkHexahedron);
    parts.push_back(kPartCar);
  }

  const auto vectors = [&](const std::vector<Eigen::Vector3d>& values) {
    for (const Eigen::Vector3d& x : values) fmt::print(out, "{:.9g} {:.9g} {:.9g}\n", x.x(), x.y(), x.z());
  };
  fmt::print(out, "<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                  "header_type=\"UInt64\">\n<UnstructuredGrid>\n"
                  "<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
                  "{:.9g}</DataArray>\n</FieldData>\n"
                  "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
             frame.t, positions.size(), cells.size());
  fmt::print(out, "<PointData Vectors=\"displacement\">\n<DataArray type=\"Float64\" Name=\"displacement\" "
                  "NumberOfComponents=\"3\" format=\"ascii\">\n");
  vectors(displacements);
  fmt::print(out, "</DataArray>\n</PointData>\n<CellData Scalars=\"part\">\n"
                  "<DataArray type=\"Int32\" Name=\"part\" format=\"ascii\">\n");
  for (const int part : parts) fmt::print(out, "{}\n", part);
  fmt::print(out, "</DataArray>\n</CellData>\n<Points>\n"
                  "<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  vectors(positions);
  fmt::print(out, "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (const auto& cell : cells) fmt::print(out, "{}\n", fmt::join(cell, " "));
  fmt::print(out, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  std::size_t offset = 0;
  for (const auto& cell : cells) fmt::print(out, "{}\n", offset += cell.size());
  fmt::print(out, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (const int type : types) fmt::print(out, "{}\n", type);
  fmt::print(out, "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
}

std::filesystem::path VtkSeries::write() const {
  make_output_directory(options_.dir);
  std::vector<std::string> names;
  for (const Frame& frame : frames_) {
    names.push_back(fmt::format("frame_{:06}.vtu", frame.row));
    write_atomically(options_.dir / names.back(), [&](std::ostream& out) { write_frame(frame, out); });
  }
  // The collection last: it lists frames that are all written whole.
  const std::filesystem::path collection = options_.dir / "series.pvd";
  write_atomically(collection, [&](std::ostream& pvd) {
    fmt::print(pvd, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                    "<Collection>\n");
    for (std::size_t k = 0; k < frames_.size(); ++k)
      fmt::print(pvd, "<DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", frames_[k].t, names[k]);
    fmt::print(pvd, "</Collection>\n</VTKFile>\n");
  });
  return collection;
}

}  // namespace monovbi
