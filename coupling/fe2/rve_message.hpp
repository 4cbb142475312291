#pragma once
// An RVE's converged state and internal variables as bytes, for the messages between MPI
// ranks (fe2_distribution.hpp: an RVE moved to another rank, the RVEs gathered to rank 0
// for output and checkpoints). The fields are the ones the checkpoint stores, from the
// same lists: the disk and pair-history fields of dem/dem_state_io.hpp and the checkpoint's
// info row (fe2_checkpoint.hpp), so that a field added there travels too. Doubles travel
// with their bits, and the receiver rebuilds the RVE as a commit or a restart does
// (build_rve): a moved RVE continues with the same bits as one that stayed.
#include "core/byte_buffer.hpp"
#include "coupling/fe2/rve_material.hpp"

namespace fdem::fe2 {

void put_snapshot(core::ByteWriter& w, const RveSnapshot& s);
RveSnapshot get_snapshot(core::ByteReader& r);
// The numbers of an RvePointInfo (failure: see put_failure), as the checkpoint's info row.
void put_info(core::ByteWriter& w, const RvePointInfo& in);
RvePointInfo get_info(core::ByteReader& r);
// A failed update's info with its message.
void put_failure(core::ByteWriter& w, const RvePointInfo& in);
RvePointInfo get_failure(core::ByteReader& r);

}  // namespace fdem::fe2
