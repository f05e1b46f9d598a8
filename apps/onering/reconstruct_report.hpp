#pragma once
// The spherical embedding's report (onering/reconstruct/spherical_embedding.hpp) as the
// summary on stdout and as JSON, for onering reconstruct and onering bench reconstruct.

#include "onering/reconstruct/spherical_embedding.hpp"

#include <filesystem>
#include <string>

namespace onering::cli {

/// The report as a few lines on stdout: the mesh's topology, the faces against the analysis
/// normals, edge lengths, what each step did, and the time per step.
void print_embedding_report(const EmbeddingReport& r);

/// The report as one JSON object (every count and time; `extra` is inserted verbatim as more
/// members, e.g. "\"analysis_s\": 1.2", or empty).
std::string embedding_json(const EmbeddingReport& r, const std::string& extra = {});

/// Writes `text` to `file` through a temporary file beside it (no partial file on failure).
/// \throws InputError naming the file when it cannot be written.
void write_text_atomically(const std::filesystem::path& file, const std::string& text);

}  // namespace onering::cli
