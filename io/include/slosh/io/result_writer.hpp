#pragma once
// Writing run results: the JSON result document, CSV time series, and HDF5 with an XDMF file
// beside it so ParaView opens the snapshots. All three carry the same content.

#include <string>

#include <nlohmann/json.hpp>

#include "slosh/core/accelerogram.hpp"
#include "slosh/core/result.hpp"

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

/// Writes the HDF5 file: root attributes status, model, reason, end_time and effective_json (the
/// effective parameters as JSON text); /parameters (attributes from effective, flattened with
/// '.' in nested names: doubles, int64, uint8 for bools, UTF-8 strings, 1-D doubles for arrays of
/// numbers, JSON text for other arrays, an empty attribute for null), /record/{time,accel},
/// /time, /probes/<name> (attribute x), /force, /peaks (attributes <probe>.max, .t_max, .min,
/// .t_min, force.max_abs, force.t), /diagnostics (attributes, dataset kinetic_energy),
/// /snapshots/<index>/{position,velocity,density,pressure,surface,connectivity} with attribute
/// t (connectivity: particle indices 0..N-1 for the XDMF topology). Datasets carry a units
/// attribute. Writes a temporary file beside path (temporary_path_for), fsyncs and renames, so
/// a reader never sees a partial file. Also writes the XDMF 3 companion (path with ".xmf" in
/// place of ".h5", or path + ".xmf") the same way; it refers to the HDF5 file by its base name,
/// so the pair can be moved together. A run without particle snapshots (the linear model) has
/// nothing for ParaView to show and gets no XDMF file (a stale one is removed). Throws
/// std::runtime_error naming the path and the HDF5 object on failure; no temporary file is
/// left behind.
void write_hdf5(const std::string& path, const core::RunResult& result,
                const nlohmann::json& effective, const core::Accelerogram& record);

/// Writes text to path atomically (temporary file, fsync, rename). Throws std::runtime_error
/// naming the path; no temporary file is left behind.
void write_file_atomic(const std::string& path, const std::string& text);

/// text with & < > " ' written as XML character entities, for attribute values and text nodes
/// (the XDMF file beside an HDF5 result; the benches' SVG charts).
std::string xml_escaped(const std::string& text);

/// A name for a temporary file in the directory of path, unique among the writers of all
/// processes on the host: path + ".tmp.<pid>.<counter>".
std::string temporary_path_for(const std::string& path);

/// Makes the complete, closed file tmp durable (fsync), renames it to path and syncs the
/// directory. On failure removes tmp and throws std::runtime_error naming path.
void commit_temporary(const std::string& tmp, const std::string& path);

}  // namespace slosh::io
