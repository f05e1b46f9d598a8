#include "openmesh_messages.hpp"

#include <OpenMesh/Core/System/omstream.hh>

#include <cctype>
#include <iostream>
#include <mutex>
#include <sstream>

namespace onering::detail {

namespace {
std::recursive_mutex& openmesh_mutex() {
  static std::recursive_mutex m;
  return m;
}
}  // namespace

// OpenMesh's omerr and omlog write to std::cerr. We do not reconnect them: OpenMesh 9's
// multiplex_streambuf::disconnect() drops its target without deleting it (a leak per call, found
// by fuzzing read_mesh under LeakSanitizer). Instead std::cerr's buffer is swapped for ours while
// the guard lives, under the lock; our own code never writes to std::cerr.
struct OpenMeshMessages::Impl {
  std::lock_guard<std::recursive_mutex> lock{openmesh_mutex()};
  std::ostringstream text;
  std::streambuf* cerr_buffer = nullptr;
};

OpenMeshMessages::OpenMeshMessages() : impl_(new Impl) {
  omerr().flush();
  omlog().flush();
  std::cerr.flush();
  impl_->cerr_buffer = std::cerr.rdbuf(impl_->text.rdbuf());
}

OpenMeshMessages::~OpenMeshMessages() {
  omerr().flush();
  omlog().flush();
  std::cerr.rdbuf(impl_->cerr_buffer);
  delete impl_;
}

std::string OpenMeshMessages::first_message() {
  omerr().flush();
  omlog().flush();
  std::cerr.flush();
  std::istringstream in(impl_->text.str());
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty()) return line.substr(0, 120);
  }
  return {};
}

}  // namespace onering::detail
