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

struct OpenMeshMessages::Impl {
  std::lock_guard<std::recursive_mutex> lock{openmesh_mutex()};
  std::ostringstream text;
  bool err_had_cerr = false, log_had_cerr = false, log_had_cout = false;
};

OpenMeshMessages::OpenMeshMessages() : impl_(new Impl) {
  impl_->err_had_cerr = omerr().disconnect(std::cerr);
  impl_->log_had_cerr = omlog().disconnect(std::cerr);
  impl_->log_had_cout = omlog().disconnect(std::cout);
  omerr().connect(impl_->text);
  omlog().connect(impl_->text);
}

OpenMeshMessages::~OpenMeshMessages() {
  omerr().flush();
  omlog().flush();
  omerr().disconnect(impl_->text);
  omlog().disconnect(impl_->text);
  if (impl_->err_had_cerr) omerr().connect(std::cerr);
  if (impl_->log_had_cerr) omlog().connect(std::cerr);
  if (impl_->log_had_cout) omlog().connect(std::cout);
  delete impl_;
}

std::string OpenMeshMessages::first_message() {
  omerr().flush();
  omlog().flush();
  std::istringstream in(impl_->text.str());
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty()) return line.substr(0, 120);
  }
  return {};
}

}  // namespace onering::detail
