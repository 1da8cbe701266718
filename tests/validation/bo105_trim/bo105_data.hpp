#pragma once
// Reader of trim_vs_speed.csv (Bo 105 flight test and Helisim, methodology §2.3; airspeed in
// km/h in the file, converted here to kt).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hector::trim::validation {

struct DataPoint {
  double airspeed_kt = 0.0;
  double value = 0.0;
};

inline std::vector<DataPoint> ReadSeries(const std::string& path, const std::string& source,
                                         const std::string& quantity) {
  std::ifstream in(path);
  std::string line;
  std::vector<DataPoint> out;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string src, q, v, x;
    std::getline(s, src, ',');
    std::getline(s, q, ',');
    std::getline(s, v, ',');
    std::getline(s, x, ',');
    if (src == source && q == quantity) {
      out.push_back({std::stod(v) / 1.852, std::stod(x)});
    }
  }
  return out;
}

}  // namespace hector::trim::validation
