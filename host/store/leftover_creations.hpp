// The files a store's creation leaves when it is killed: MapStore::create builds the store as
// `<path>.creating-<number>` (with SQLite's `-journal` beside it while its transaction runs) and
// renames it to `<path>`, so a kill before the rename leaves those two. The next create or
// writable open of `<path>` removes them (docs/map-store.md, "Crashes").
#pragma once

#include <string>
#include <vector>

namespace ratslam::store {

//! Removes `<path>.creating-<digits>` and `<path>.creating-<digits>-journal` in path's folder,
//! and nothing else: not a file another process is creating right now (one that holds SQLite's
//! lock on it), nor any other name. Returns the names removed; a file that cannot be removed is
//! left (the store itself is not affected).
std::vector<std::string> remove_leftover_creations(const std::string& path);

}  // namespace ratslam::store
