// The XDMF index of one kind of snapshot record: a temporal collection with one uniform grid per
// snapshot that holds records of the kind (ParaView 5.11's XDMF reader fails on a grid without
// any), reading its geometry and arrays from the snapshot files by paths relative to the index.
// Topologies carry no connectivity: the reader makes cell c of the nodes [c n, (c + 1) n).
#pragma once
#include <filesystem>
#include <span>
#include <string>

#include "io/snapshot_layout.hpp"

namespace dem::io::snapshot {

// The index text of `kind` over `snapshots` (sorted by step); `name` names the collection.
std::string xdmf_index(int kind, const std::string& name,
                       std::span<const IndexedSnapshot> snapshots);

// Writes `text` to a temporary file beside `target` and renames it over `target`.
void replace_file(const std::filesystem::path& target, const std::string& text);

}  // namespace dem::io::snapshot
