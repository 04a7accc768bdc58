#pragma once
// The embedded default job: the seed paper's tank and numerics under the project's own
// synthetic ground motion, so that the service and the CLI run without any file.

#include <nlohmann/json.hpp>

namespace slosh::api {

/// The paper's tank (0.4 x 0.4 m, 0.1 m of water, breadth 0.3 m), "paper" numerics, a 10 s
/// synthetic record of PGA 0.2457 g, probes near the walls and at the centre.
nlohmann::json default_job();

}  // namespace slosh::api
