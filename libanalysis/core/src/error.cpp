#include "onering/core/error.hpp"

#include <string>

namespace onering::detail {

void assertion_failed(const char* expr, const char* file, int line) {
  throw InternalError(std::string("internal error: ONERING_ASSERT(") + expr + ") failed at " + file + ":" +
                      std::to_string(line));
}

}  // namespace onering::detail
