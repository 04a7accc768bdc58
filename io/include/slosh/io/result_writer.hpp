#pragma once
// Writing run results: the JSON result document, CSV time series, and HDF5 with an XDMF file
// beside it so ParaView opens the snapshots. All three carry the same content.

#include <nlohmann/json.hpp>
#include <string>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/result.hpp"
#include "slosh/io/atomic_files.hpp"

namespace slosh::io {

/// Options that thin the JSON result document. The window [t0, t1] and every apply alike to
/// time, the probe elevations, force and diagnostics.kinetic_energy: of the samples inside the
/// window the first and every every-th after it are kept. Snapshots are kept when their time is
/// inside the window. Peaks are always those of the whole run.
struct JsonOptions {
  int every = 1;                   // keep every N-th time sample (values below 1 count as 1)
  double t0 = -1e300, t1 = 1e300;  // keep samples with t0 <= t <= t1 (s)
  bool snapshots = true;           // include the particle snapshots ("snapshots": [] if false)
};

/// The result document: {"status", "model", "model_choice", "reason", "end_time", "effective", "time",
/// "probes", "force", "peaks", "snapshots", "diagnostics"}, with effective the derived
/// parameters of the run (copied as given). reason is null on success. Non-finite numbers
/// (NaN, inf) become null, so the document is always valid JSON.
nlohmann::json result_to_json(const core::RunResult& result, const nlohmann::json& effective,
                              const JsonOptions& options = {});

/// A result document (result_to_json) read back into a RunResult: series, peaks, snapshots and
/// diagnostics; null numbers become NaN. Probes come in the order of effective.output.probes.
/// Throws std::runtime_error (or nlohmann::json::exception) when the document is malformed.
core::RunResult result_from_json(const nlohmann::json& document);

/// One snapshot as JSON: {"t", "position", "velocity", "density", "pressure", "surface"}.
nlohmann::json snapshot_to_json(const core::Snapshot& snapshot);

/// CSV of the time series: header "t,<probe names...>,force,kinetic_energy", one row per output
/// time, lines ending in "\n". Numbers are written in the shortest form that reads back to the
/// same double ("nan", "inf" for non-finite values); a missing value is an empty field. Names
/// holding a comma, quote or line break are quoted as RFC 4180 says.
std::string result_to_csv(const core::RunResult& result);

/// The HDF5 result file: root attributes status, model, reason, end_time and effective_json (the
/// effective parameters as JSON text); /parameters (attributes from effective, flattened with
/// '.' in nested names: doubles, int64, uint8 for bools, UTF-8 strings, 1-D doubles for arrays of
/// numbers, JSON text for other arrays, an empty attribute for null), /record/{time,accel},
/// /time, /probes/<name> (attribute x), /force, /peaks (attributes <probe>.max, .t_max, .min,
/// .t_min, force.max_abs, force.t), /diagnostics (attributes, dataset kinetic_energy),
/// /snapshots/<index>/{position,velocity,density,pressure,surface,connectivity} with attribute
/// t (connectivity: particle indices 0..N-1 for the XDMF topology). Datasets carry a units
/// attribute. Writes path with its XDMF 3 companion (path with ".xmf" in place of ".h5", or
/// path + ".xmf"), which refers to the HDF5 file by its base name so that the pair can be moved
/// together; both are one FileGroup, so a reader never sees a partial file and a failure leaves
/// neither. A run without particle snapshots (the linear model) has nothing for ParaView to
/// show and gets no XDMF file (a stale one is removed). Throws std::runtime_error naming the
/// path and the HDF5 object when the file cannot be built, WriteError when it cannot be written.
void write_hdf5(const std::string& path, const core::RunResult& result,
                const nlohmann::json& effective, const core::Accelerogram& record,
                const WriteBytes& write = write_all);

/// Where write_results puts the files of a run; an empty path is not written.
struct ResultPaths {
  std::string h5;    // write_hdf5's file, its XDMF companion beside it
  std::string csv;   // result_to_csv
  std::string json;  // result_to_json with every snapshot
};

/// Writes the result files of a run as one FileGroup: each is built in memory and written under
/// a temporary name, and only once all are complete are they renamed into place. On failure
/// throws (WriteError when a file could not be written, naming it and the system's reason) and
/// leaves none of the files it was to write; the files of those names from before are kept,
/// unless the failure came after the first rename.
void write_results(const ResultPaths& paths, const core::RunResult& result,
                   const nlohmann::json& effective, const core::Accelerogram& record,
                   const WriteBytes& write = write_all);

/// text with & < > " ' written as XML character entities, for attribute values and text nodes
/// (the XDMF file beside an HDF5 result; the benches' SVG charts).
std::string xml_escaped(const std::string& text);

}  // namespace slosh::io
