#pragma once
// Private: OpenMesh's error and log streams captured into a string while the guard lives.
// OpenMesh reports failed add_face calls and reader problems on its process-global omerr/omlog
// streams (stderr by default); a library must not print, so callers read the text instead.

#include <string>

namespace onering::detail {

/// Redirects omerr/omlog into a buffer; restores them on destruction. Holds a process-wide lock:
/// the streams (and OpenMesh's IO manager) are global singletons.
class OpenMeshMessages {
 public:
  OpenMeshMessages();
  ~OpenMeshMessages();
  OpenMeshMessages(const OpenMeshMessages&) = delete;
  OpenMeshMessages& operator=(const OpenMeshMessages&) = delete;
  /// The first message, trimmed to one line of at most 120 characters, or "".
  std::string first_message();

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace onering::detail
