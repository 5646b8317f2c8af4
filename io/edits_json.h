// The edits file (edits.json): the manual edits of `citymorph edit`, replayed by `--edits` (docs/editor.md). A JSON
// object {"citymorph_edits": 1, "edits": [ {"op": ..., ...}, ... ]}, the edits in the order made; coordinates in the
// input's CRS, so an edit outlives a change of the data around it.
#pragma once

#include <string>
#include <vector>

#include "core/edits.h"

namespace citymorph::io {

inline constexpr int kEditsVersion = 1;

// Throws InputError naming `origin` (a file, or "request"), the edit (from 1) and the reason.
std::vector<Edit> parse_edits(const std::string& text, const std::string& origin);
// One edit as its JSON object (the form the file holds), or from it.
std::string edit_json(const Edit& edit);
Edit parse_edit(const std::string& text, const std::string& origin);

std::string edits_json(const std::vector<Edit>& edits);
std::vector<Edit> read_edits(const std::string& path);
// Written whole to a temporary file beside `path`, then renamed over it: a reader never sees half a file.
void write_edits(const std::vector<Edit>& edits, const std::string& path);

}  // namespace citymorph::io
