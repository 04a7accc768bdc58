// The neighbour structure of the SPH engine: ghosts (from the wall treatment), the cell-linked
// list, the gather into cell order and the gather-only Verlet list (Verlet 1967).

#include <algorithm>
#include <cstring>

#include "slosh/core/accelerogram.hpp"
#include "sph/internal.hpp"
#include "sph/records.hpp"
#include "sph/walls.hpp"
#include "sph/worker.hpp"

namespace slosh::core {
namespace sph {

int ghost_capacity(const SimParams& p, double band) {
  const bool roomy = p.tank.length >= 2.0 * band && p.tank.height >= 2.0 * band;
  return (roomy ? 3 : 8) * p.particles;
}

namespace {

// The records of fluid slots [slots.first, slots.last) and of the ghosts ghost_slots[g0, g1):
// the fields F (RecordFields) of them, positions, velocities, and densities with their
// reciprocals; with pressure_under and the densities, p/rho^2 too, the ghosts' under the body
// force of that ground acceleration (the values MirroredGhosts::gather_pressure() writes). The
// slots' reciprocals, p/rho^2 and records come first (write_slot_records, records.hpp), then
// the ghosts', which read the slots' reciprocals when the range is every slot.
template <int F>
void gather_range(const SimParams& p, SimState& s, SlotRange slots, int g0, int g1,
                  const GroundAccel* pressure_under) {
  constexpr bool kPositions = F & kRecordPositions, kVelocities = F & kRecordVelocities,
                 kDensities = F & kRecordDensities;
  const Particles& fluid = s.particles;
  const WallGhosts& ghosts = s.ghosts;
  NeighbourLists& nl = s.neighbours;
  const int n = p.particles;
  double* __restrict kin = nl.kin.data();
  double* __restrict mat = nl.mat.data();
  double* __restrict inv = nl.inv_rho.data();
  double* __restrict prr = nl.p_rho2.data();
  const double* __restrict rho = fluid.rho.data();
  const double* __restrict pres = fluid.p.data();
  const bool every_slot = slots.first == 0 && slots.last == n;
  const bool with_pressure = kDensities && pressure_under;
  SlotRecords w{fluid.x.data(), fluid.y.data(), fluid.u.data(),  fluid.v.data(),
                rho,            pres,           nl.group_rows.data(), inv,
                prr,            kin,            mat};
  w.positions = kPositions;
  w.velocities = kVelocities;
  w.densities = kDensities;
  w.pressure = with_pressure;
  write_slot_records(w, slots.first, slots.last);  // slot r's record (Particles)
  const double fx = with_pressure ? -pressure_under->x : 0.0;  // m/s^2, the tank frame's
  const double fy = with_pressure ? -(kGravity + pressure_under->y) : 0.0;  // body force
  for (int j = g0; j < g1; ++j) {
    const int a = nl.ghost_slots[j], g = nl.order[a] - n, src = ghosts.source[g];
    const double mx = ghosts.sign_x[g], my = ghosts.sign_y[g];
    double* q = kin + 4 * a;
    double* m = mat + 4 * a;
    if constexpr (kPositions) {
      q[0] = ghosts.offset_x[g] + mx * fluid.x[src];
      q[1] = ghosts.offset_y[g] + my * fluid.y[src];
    }
    if constexpr (kVelocities) {
      q[2] = mx * fluid.u[src];
      q[3] = my * fluid.v[src];
    }
    if constexpr (kDensities) {
      m[0] = rho[src];
      m[1] = every_slot ? inv[src] : 1.0 / rho[src];  // (the source may be another chunk's)
      if (with_pressure) m[2] = MirroredGhosts::ghost_p_rho2(p, s, fx, fy, a, src);
    }
  }
}

// gather_range<F> of the fields asked, F a constant of the call.
void gather_range_of(RecordFields fields, const SimParams& p, SimState& s, SlotRange slots,
                     int g0, int g1, const GroundAccel* pressure_under) {
  switch (fields) {
    case kRecordPositions:
      return gather_range<kRecordPositions>(p, s, slots, g0, g1, pressure_under);
    case kRecordVelocities:
      return gather_range<kRecordVelocities>(p, s, slots, g0, g1, pressure_under);
    case kRecordDensities:
      return gather_range<kRecordDensities>(p, s, slots, g0, g1, pressure_under);
    default: return gather_range<kRecordAll>(p, s, slots, g0, g1, pressure_under);
  }
}

}  // namespace

void gather(const SimParams& p, SimState& s, const GroundAccel* pressure_under) {
  gather_fields(p, s, kRecordAll, pressure_under);
}

void gather_fields(const SimParams& p, SimState& s, RecordFields fields,
                   const GroundAccel* pressure_under) {
  gather_range_of(fields, p, s, {0, p.particles}, 0, s.ghosts.count, pressure_under);
}

namespace {

// Slot r of `field` takes the value of slot from[r], r < n, through `scratch` (of n at least),
// in place, so that pointers into the field stay valid.
template <class T, class S>
void move_field(std::vector<T>& field, const int* from, int n, std::vector<S>& scratch) {
  S* __restrict tmp = scratch.data();
  T* __restrict f = field.data();
  for (int r = 0; r < n; ++r) tmp[r] = static_cast<S>(f[from[r]]);
  for (int r = 0; r < n; ++r) f[r] = static_cast<T>(tmp[r]);
}

// Moves every particle to the slot of its row (Particles): its fields, id and bounce count,
// and the integrator's data of it (the valid slots of the AB4 history, or the symplectic
// rates), and points the records and the ghosts at the new slots. Nothing is
// computed, so the trajectory is the same bits as without the move.
void move_to_row_order(const SimParams& p, SimState& s) {
  NeighbourLists& nl = s.neighbours;
  Particles& fluid = s.particles;
  const int n = p.particles;
  int* __restrict from = nl.came_from.data();
  int* __restrict to = nl.moved_to.data();
  for (int r = 0; r < n; ++r) {
    const int a = nl.group_rows[r];
    from[r] = nl.order[a];
    to[from[r]] = r;
    nl.order[a] = r;
  }
  for (int g = 0; g < s.ghosts.count; ++g) s.ghosts.source[g] = to[s.ghosts.source[g]];
  std::vector<double>& tmp = nl.move_scratch;
  for (auto* f : {&fluid.x, &fluid.y, &fluid.u, &fluid.v, &fluid.rho, &fluid.p})
    move_field(*f, from, n, tmp);
  move_field(fluid.id, from, n, nl.move_scratch_int);
  move_field(s.diagnostics.bounced, from, n, nl.move_scratch_int);
  if (Ab4History* h = std::get_if<Ab4History>(&s.integrator)) {
    for (int k = 0; k < h->count; ++k) {  // the valid slots, newest first
      ParticleRates& r = h->slot[(h->head + 4 - k) & 3];
      for (auto* f : {&r.du, &r.dv, &r.drho}) move_field(*f, from, n, tmp);
    }
  } else if (SymplecticRates* r = std::get_if<SymplecticRates>(&s.integrator)) {
    for (auto* f : {&r->du, &r->dv, &r->drho_start, &r->drho_end}) move_field(*f, from, n, tmp);
  }
}

}  // namespace

namespace {

// One part of the rows of the list: the fluid particles of cells [c_begin, c_end) in cell
// order, each row the candidates within h + skin in its own and the eight cells around it
// (list_candidates), in cell order, padded with the far-away slot to a multiple of kLanes, into
// the part's row_scratch; its row offsets, sorted positions and row count in the part's
// row_begin, row_position and part_rows.
struct RowPart {
  const SimParams* p;
  NeighbourLists* nl;
  int part, c_begin, c_end;
};

void build_rows(void* context) {
  const RowPart& job = *static_cast<const RowPart*>(context);
  NeighbourLists& nl = *job.nl;
  const SimParams& p = *job.p;
  const double reach = p.h + nl.skin, reach2 = reach * reach;
  const int* cs = nl.cell_start.data();
  std::vector<int>& scratch = nl.row_scratch[job.part];
  int* const begin = nl.row_begin[job.part].data();
  int* const position = nl.row_position[job.part].data();
  const int pad = nl.pad_index;
  int count = 0, rows = 0;
  for (int c = job.c_begin; c < job.c_end; ++c) {
    if (cs[c] == cs[c + 1]) continue;
    const int cy = c / nl.ncx, cx = c - cy * nl.ncx;
    // the three rows of cells around c: each a contiguous range of sorted positions
    int lo[3], hi[3], ranges = 0, candidates = 0;
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = cy + dy;
      if (y < 0 || y >= nl.ncy) continue;
      const int row = y * nl.ncx;
      lo[ranges] = cs[row + std::max(cx - 1, 0)];
      hi[ranges] = cs[row + std::min(cx + 1, nl.ncx - 1) + 1];
      candidates += hi[ranges] - lo[ranges];
      ++ranges;
    }
    for (int a = cs[c]; a < cs[c + 1]; ++a) {
      if (nl.mat[4 * a + 3] != 0.0) continue;
      // room for every candidate, the filter's overrun and the padding; the scratch grows
      // only under extreme clustering
      const std::size_t need = static_cast<std::size_t>(count + candidates + 8 + kLanes);
      if (need > scratch.size()) scratch.resize(2 * need);
      int* __restrict out = scratch.data();
      begin[rows] = count;
      position[rows++] = a;
      const double xa = nl.sorted_x[a], ya = nl.sorted_y[a];
      for (int r = 0; r < ranges; ++r)
        count += list_candidates(nl.sorted_x.data(), nl.sorted_y.data(), lo[r], hi[r], a, xa,
                                 ya, reach2, out + count);
      while ((count - begin[rows - 1]) % kLanes != 0) out[count++] = 4 * pad;
    }
  }
  begin[rows] = count;
  nl.part_rows[job.part] = rows;
}

// Row r of the whole list (part 0's rows, then part 1's): its entries in the part's scratch,
// and their count in length.
const int* row_entries(const NeighbourLists& nl, int r, int& length) {
  const int part = r < nl.part_rows[0] ? 0 : 1, q = r - part * nl.part_rows[0];
  const int b = nl.row_begin[part][q];
  length = nl.row_begin[part][q + 1] - b;
  return nl.row_scratch[part].data() + b;
}

// One chunk's share of the end of a rebuild (rebuild()).
struct RebuildChunk {
  const SimParams* p;
  SimState* s;
  int chunk;
};

// Interleaves the rows of the chunk's groups into the list at the groups' offsets: four
// entries of the first row, four of the second, ..., each four in the slots of kSlotOfEntry;
// the shorter row padded (each row's length is a multiple of kLanes already).
void interleave_chunk(void* context) {
  const RebuildChunk& job = *static_cast<const RebuildChunk*>(context);
  NeighbourLists& nl = job.s->neighbours;
  const int rows = nl.part_rows[0] + nl.part_rows[1];
  int* __restrict entries = nl.entries.data();
  int padding[kLanes];
  std::fill(padding, padding + kLanes, 4 * nl.pad_index);
  for (int g = nl.chunk_start[job.chunk]; g < nl.chunk_start[job.chunk + 1]; ++g) {
    int k = nl.group_start[g], l0 = 0, l1 = 0;
    const int* first = row_entries(nl, 2 * g, l0);
    const int* second = 2 * g + 1 < rows ? row_entries(nl, 2 * g + 1, l1) : padding;
    for (int j = 0; j < std::max(l0, l1); j += kLanes) {
      typedef int i4 __attribute__((vector_size(16)));
      i4 a, b;
      std::memcpy(&a, j < l0 ? first + j : padding, sizeof a);
      std::memcpy(&b, j < l1 ? second + j : padding, sizeof b);
      static_assert(kSlotOfEntry[1] == 2 && kSlotOfEntry[2] == 1);  // the middle two swapped
      a = __builtin_shufflevector(a, a, 0, 2, 1, 3);
      b = __builtin_shufflevector(b, b, 0, 2, 1, 3);
      std::memcpy(entries + k, &a, sizeof a);
      std::memcpy(entries + k + kLanes, &b, sizeof b);
      k += kGroupLanes;
    }
  }
}

// The chunk's records (every field, of its slots and its ghosts) and its slots' positions at
// the rebuild.
void gather_built_chunk(void* context) {
  const RebuildChunk& job = *static_cast<const RebuildChunk*>(context);
  const SimParams& p = *job.p;
  SimState& s = *job.s;
  NeighbourLists& nl = s.neighbours;
  const SlotRange slots = chunk_slots(p, nl, job.chunk);
  gather_range_of(kRecordAll, p, s, slots, nl.chunk_ghosts[job.chunk],
                  nl.chunk_ghosts[job.chunk + 1], nullptr);
  for (int i = slots.first; i < slots.last; ++i) {
    nl.x_build[i] = s.particles.x[i];
    nl.y_build[i] = s.particles.y[i];
  }
}

}  // namespace

void rebuild(const SimParams& p, SimState& s) {
  const Particles& fluid = s.particles;
  const WallGhosts& ghosts = s.ghosts;
  NeighbourLists& nl = s.neighbours;
  const double reach = p.h + nl.skin;
  const int n = p.particles;
  int* __restrict slot_of_id = nl.slot_of_id.data();
  for (int i = 0; i < n; ++i) slot_of_id[fluid.id[i]] = i;
  MirroredGhosts::build(p, fluid, slot_of_id, s.ghosts, reach);
  const int total = n + ghosts.count, cells = nl.ncx * nl.ncy;
  const double inv = 1.0 / nl.cell_size;
  auto cell_index = [&](double x, double y) {
    const int cx = std::clamp(static_cast<int>((x + nl.cell_size) * inv), 0, nl.ncx - 1);
    const int cy = std::clamp(static_cast<int>((y + nl.cell_size) * inv), 0, nl.ncy - 1);
    return cy * nl.ncx + cx;
  };
  std::fill(nl.cell_start.begin(), nl.cell_start.end(), 0);
  for (int k = 0; k < total; ++k) {
    double x, y;
    if (k < n) {
      x = fluid.x[k];
      y = fluid.y[k];
    } else {
      const int g = k - n, src = ghosts.source[g];
      x = ghosts.offset_x[g] + ghosts.sign_x[g] * fluid.x[src];
      y = ghosts.offset_y[g] + ghosts.sign_y[g] * fluid.y[src];
    }
    const int c = cell_index(x, y);
    nl.cell_of[k] = c;
    ++nl.cell_start[c + 1];
  }
  for (int c = 0; c < cells; ++c) nl.cell_start[c + 1] += nl.cell_start[c];
  // cell_start[c] serves as a fill cursor, then is restored by one shift; within a cell the
  // fluid particles in the order of their ids, then the ghosts
  for (int j = 0; j < n; ++j) {
    const int k = slot_of_id[j];
    nl.order[nl.cell_start[nl.cell_of[k]]++] = k;
  }
  for (int k = n; k < total; ++k) nl.order[nl.cell_start[nl.cell_of[k]]++] = k;
  for (int c = cells; c > 0; --c) nl.cell_start[c] = nl.cell_start[c - 1];
  nl.cell_start[0] = 0;
  // the records' positions and kinds first (the list needs the positions; gather() fills the
  // rest once the rows are known)
  int ghost_slots = 0;
  for (int a = 0; a < total; ++a) {
    const int k = nl.order[a];
    const bool ghost = k >= n;
    nl.mat[4 * a + 3] = ghost ? 1.0 : 0.0;
    if (ghost) {
      const int g = k - n, src = ghosts.source[g];
      nl.sorted_x[a] = ghosts.offset_x[g] + ghosts.sign_x[g] * fluid.x[src];
      nl.sorted_y[a] = ghosts.offset_y[g] + ghosts.sign_y[g] * fluid.y[src];
      nl.ghost_slots[ghost_slots++] = a;
    } else {
      nl.sorted_x[a] = fluid.x[k];
      nl.sorted_y[a] = fluid.y[k];
    }
  }

  // full list, gather only: for each fluid particle, every particle closer than h + skin in
  // its own and the eight cells around it, in cell order, padded with the far-away slot to a
  // multiple of the SIMD lanes; first row by row (build_rows: the candidates of a range of
  // sorted positions, eight at a time on AVX-512, without a branch on the distance), in two
  // parts of about half the fluid particles each (the cells before the one that holds the
  // (n/2 + 1)-th, and the rest), the second on the helper thread when there is one, then
  // interleaved in groups of two rows (sph/pair_forces.hpp). The list is the same whichever
  // thread built which part.
  int split = 0;
  for (int fluid_seen = 0; split < cells && fluid_seen < n / 2; ++split)
    for (int a = nl.cell_start[split]; a < nl.cell_start[split + 1]; ++a)
      fluid_seen += nl.mat[4 * a + 3] == 0.0;
  RowPart parts[2] = {{&p, &nl, 0, 0, split}, {&p, &nl, 1, split, cells}};
  if (PairWorker* const worker = s.worker.get()) {
    worker->start(build_rows, &parts[1]);
    build_rows(&parts[0]);
    worker->wait();
  } else {
    build_rows(&parts[0]);
    build_rows(&parts[1]);
  }
  const int pad = nl.pad_index;
  // row r of the whole: part 0's rows, then part 1's; an odd count gets the padding slot's
  // empty row as the last group's second
  const int rows0 = nl.part_rows[0], rows1 = nl.part_rows[1];
  const int rows = rows0 + rows1;
  const int padded_rows = rows + rows % kGroupRows;
  for (int r = 0; r < rows; ++r)
    nl.group_rows[r] = r < rows0 ? nl.row_position[0][r] : nl.row_position[1][r - rows0];
  if (padded_rows > rows) nl.group_rows[rows] = pad;
  nl.groups = padded_rows / kGroupRows;
  // the groups' offsets: a group holds its longer row's length twice (the shorter padded)
  int k = 0;
  for (int g = 0; g < nl.groups; ++g) {
    nl.group_start[g] = k;
    int l0 = 0, l1 = 0;
    row_entries(nl, 2 * g, l0);
    if (2 * g + 1 < rows) row_entries(nl, 2 * g + 1, l1);
    k += kGroupRows * std::max(l0, l1);
  }
  nl.group_start[nl.groups] = k;
  const std::size_t longest = static_cast<std::size_t>(k) + 64;
  if (nl.entries.size() < longest) {
    nl.entries.resize(longest);
    nl.kept_fac.resize(longest);
    nl.kept_w.resize(longest);
  }
  // chunk boundaries at equal shares of the list entries
  nl.chunk_start[0] = 0;
  constexpr int chunks = NeighbourLists::kChunks;
  for (int c = 1; c < chunks; ++c) {
    const int target = static_cast<int>(static_cast<std::int64_t>(k) * c / chunks);
    nl.chunk_start[c] = static_cast<int>(
        std::lower_bound(nl.group_start.begin(), nl.group_start.begin() + nl.groups, target) -
        nl.group_start.begin());
  }
  nl.chunk_start[chunks] = nl.groups;
  // a chunk's sorted positions run from its first row on
  nl.chunk_ghosts[0] = 0;
  for (int c = 1; c < chunks; ++c) {
    const int first = nl.chunk_start[c] < nl.groups
                          ? nl.group_rows[sph::kGroupRows * nl.chunk_start[c]]
                          : total;
    nl.chunk_ghosts[c] = static_cast<int>(
        std::lower_bound(nl.ghost_slots.begin(), nl.ghost_slots.begin() + ghosts.count, first) -
        nl.ghost_slots.begin());
  }
  nl.chunk_ghosts[chunks] = ghosts.count;
  // Each chunk's groups interleaved, and later its records gathered, by the thread that runs
  // the chunk's passes, so that its entries and records are in that core's cache (the moves
  // between the cores' caches cost more than the copies); between them the particles move to
  // the slots of their rows (move_to_row_order), on the calling thread.
  RebuildChunk chunk_jobs[2] = {{&p, &s, 0}, {&p, &s, 1}};
  if (PairWorker* const worker = s.worker.get()) {
    worker->start(interleave_chunk, &chunk_jobs[1]);
    interleave_chunk(&chunk_jobs[0]);
    move_to_row_order(p, s);
    worker->wait();
    worker->start(gather_built_chunk, &chunk_jobs[1]);
    gather_built_chunk(&chunk_jobs[0]);
    worker->wait();
  } else {
    for (RebuildChunk& job : chunk_jobs) interleave_chunk(&job);
    move_to_row_order(p, s);
    for (RebuildChunk& job : chunk_jobs) gather_built_chunk(&job);
  }
  nl.max_displacement2 = 0.0;
  nl.rebuild_needed = false;
  nl.kept_valid = false;
  ++nl.rebuilds;
}

SlotRange chunk_slots(const SimParams& p, const NeighbourLists& nl, int c) {
  return {std::min(kGroupRows * nl.chunk_start[c], p.particles),
          std::min(kGroupRows * nl.chunk_start[c + 1], p.particles)};
}

void gather_chunk(const SimParams& p, SimState& s, GroundAccel a_g, int c,
                  RecordFields fields) {
  const NeighbourLists& nl = s.neighbours;
  gather_range_of(fields, p, s, chunk_slots(p, nl, c), nl.chunk_ghosts[c],
                  nl.chunk_ghosts[c + 1], &a_g);
}

bool rebuild_if_needed(const SimParams& p, SimState& s) {
  const NeighbourLists& nl = s.neighbours;
  if (!nl.rebuild_needed && 4.0 * nl.max_displacement2 <= nl.skin * nl.skin) return false;
  rebuild(p, s);
  return true;
}

void update_neighbours(const SimParams& p, SimState& s, const GroundAccel* pressure_under) {
  if (!rebuild_if_needed(p, s)) gather(p, s, pressure_under);
  else if (pressure_under) MirroredGhosts::gather_pressure(p, s, *pressure_under);
}

}  // namespace sph

void refresh_neighbours(const SimParams& p, SimState& s) { sph::rebuild(p, s); }


std::int64_t pairs_within_support(const SimParams& p, const SimState& s) {
  const NeighbourLists& nl = s.neighbours;
  const double h2 = p.h * p.h;
  std::int64_t pairs = 0;
  for (int g = 0; g < nl.groups; ++g) {
    for (int k = nl.group_start[g]; k < nl.group_start[g + 1]; ++k) {
      // lanes 0-3 of each eight belong to the group's first row, 4-7 to its second
      const int a = nl.group_rows[2 * g + ((k - nl.group_start[g]) % sph::kGroupLanes) / sph::kLanes];
      if (a == nl.pad_index) continue;  // the padding row: its entries are the padding slot too
      const double rx = nl.kin[4 * a] - nl.kin[nl.entries[k]];
      const double ry = nl.kin[4 * a + 1] - nl.kin[nl.entries[k] + 1];
      pairs += rx * rx + ry * ry < h2;
    }
  }
  return pairs;
}

}  // namespace slosh::core
