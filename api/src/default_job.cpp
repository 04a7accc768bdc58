#include "slosh/api/default_job.hpp"

namespace slosh::api {

nlohmann::json default_job() {
  return nlohmann::json::parse(R"({
    "tank": {"length": 0.4, "breadth": 0.3, "height": 0.4, "fill_height": 0.1},
    "fluid": {"density": 1000.0, "viscosity": 0.001},
    "excitation": {
      "record": {"synthetic": {"duration": 10.0, "dt": 0.01, "pga_g": 0.2457, "seed": 1}},
      "start": 0.0, "end": 10.0
    },
    "numerics": {"preset": "paper"},
    "output": {"interval": 0.01,
               "probes": [{"name": "left", "x": 0.01}, {"name": "centre", "x": 0.2},
                          {"name": "right", "x": 0.39}],
               "snapshots": [2.5, 5.0, 7.5]}
  })");
}

}  // namespace slosh::api
