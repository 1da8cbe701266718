#pragma once
// Component performance maps in the JSON form of NASA pyCycle's map files (OpenMDAO/pyCycle,
// pycycle/maps, Apache-2.0; shipped in data/engine-maps/): compressor maps give WcMap, effMap and
// PRmap indexed [alpha][NcMap][RlineMap]; turbine maps give WpMap and effMap indexed
// [alpha][NpMap][PRmap]. hector reads the first alpha slice (alphaMap[0]: 0 for the compressors,
// 1 for the pyCycle turbines, whose two slices are identical) and interpolates bilinearly in
// (speed, R-line or PR) within a grid cell, as pyCycle's default 'slinear' map interpolation does.
// Outside the grid the value is extrapolated linearly from the edge cell and flagged.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hector::engine {

enum class MapKind { kCompressor, kTurbine };

/// One interpolated map value. When out_of_map is set the value is a linear extrapolation from
/// the nearest edge cell and must not be trusted as map data.
struct MapLookup {
  double value = 0.0;
  bool speed_out_of_map = false;  // speed outside [speeds.front(), speeds.back()]
  bool x_out_of_map = false;      // R-line (compressor) or PR (turbine) outside its axis
  bool out_of_map() const { return speed_out_of_map || x_out_of_map; }
};

/// A compressor or turbine map (units as in the file: corrected speed as stored — pyCycle's
/// compressors are normalised to 1, its turbines in percent —, corrected flow lbm/s).
class ComponentMap {
 public:
  /// Parses the JSON text; `file` names the source in errors. Throws hector::ConfigError naming
  /// the file and field (e.g. "WcMap[0][3]") on malformed JSON, a missing or mistyped field, an
  /// axis that is not strictly increasing with >= 2 finite entries, or a table of the wrong shape.
  static ComponentMap Parse(std::string_view json_text, const std::string& file);
  /// Reads and parses a map file (ConfigError naming the file if it cannot be read).
  static ComponentMap Load(const std::filesystem::path& path);

  const std::string& name() const { return name_; }
  const std::string& file() const { return file_; }
  MapKind kind() const { return kind_; }
  /// The alpha value of the slice in use (alphaMap[0]).
  double alpha() const { return alpha_; }
  /// "NcMap" or "NpMap"; "RlineMap" or "PRmap".
  const std::string& speed_field() const { return speed_field_; }
  const std::string& x_field() const { return x_field_; }
  const std::vector<double>& speeds() const { return speeds_; }
  const std::vector<double>& x_values() const { return x_values_; }
  /// The stall R-line of a compressor map, if the file gives one.
  std::optional<double> rline_stall() const { return rline_stall_; }
  /// Table names: WcMap, effMap, PRmap (compressor) or WpMap, effMap (turbine).
  std::vector<std::string> table_names() const;
  bool HasTable(std::string_view table) const;
  /// Grid value at speed index i, x index j of the alpha slice in use.
  double Node(std::string_view table, std::size_t i_speed, std::size_t j_x) const;
  /// Bilinear interpolation of `table` at (speed, x); flags and extrapolates outside the grid.
  /// Throws hector::ModelError for an unknown table or a non-finite argument.
  MapLookup Interpolate(std::string_view table, double speed, double x) const;

 private:
  struct Table {
    std::string name;
    std::vector<double> values;  // row-major [speed][x], alpha slice 0
  };
  const Table& FindTable(std::string_view table) const;

  std::string name_;
  std::string file_;
  MapKind kind_ = MapKind::kCompressor;
  double alpha_ = 0.0;
  std::string speed_field_;
  std::string x_field_;
  std::vector<double> speeds_;
  std::vector<double> x_values_;
  std::optional<double> rline_stall_;
  std::vector<Table> tables_;
};

}  // namespace hector::engine
