#pragma once
// Writing run results: the JSON result document, CSV time series, and HDF5 with an XDMF file
// beside it so ParaView opens the snapshots. All three carry the same content.

#include <string>

#include <nlohmann/json.hpp>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/result.hpp"

namespace slosh::io {

/// Options that thin the JSON result document.
struct JsonOptions {
  int every = 1;                 // keep every N-th time sample
  double t0 = -1e300, t1 = 1e300; // keep samples with t0 <= t <= t1 (s)
  bool snapshots = true;         // include the particle snapshots
};

/// The result document: {"status", "model", "reason", "effective", "time", "probes", "force",
/// "peaks", "snapshots", "diagnostics"}, with effective the derived parameters of the run.
nlohmann::json result_to_json(const core::RunResult& result, const nlohmann::json& effective,
                              const JsonOptions& options = {});

/// One snapshot as JSON: {"t", "position", "velocity", "density", "pressure", "surface"}.
nlohmann::json snapshot_to_json(const core::Snapshot& snapshot);

/// CSV of the time series: header "t,<probe names...>,force,kinetic_energy", one row per output.
std::string result_to_csv(const core::RunResult& result);

/// Writes the HDF5 file: /parameters (attributes from effective, flattened with '.' in nested
/// names), /record/{time,accel}, /time, /probes/<name> (attribute x), /force, /peaks (attributes),
/// /diagnostics (attributes), /snapshots/<index>/{position,velocity,density,pressure,surface}
/// with attribute t. Writes path + ".tmp", fsyncs and renames, so a reader never sees a partial
/// file. Also writes the XDMF companion (path with ".xmf" in place of ".h5") the same way.
/// Throws std::runtime_error naming the path on failure.
void write_hdf5(const std::string& path, const core::RunResult& result,
                const nlohmann::json& effective, const core::Accelerogram& record);

/// Writes text to path atomically (temporary file, fsync, rename). Throws std::runtime_error.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace slosh::io
