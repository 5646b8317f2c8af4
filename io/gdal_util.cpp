#include "io/gdal_util.h"

#include <cpl_error.h>
#include <gdal.h>

#include <mutex>

namespace citymorph::io {

void ensure_gdal() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

GdalMessages::GdalMessages() {
  CPLPushErrorHandlerEx([](CPLErr c, CPLErrorNum n, const char* m) { handler(c, n, m); }, this);
}

GdalMessages::~GdalMessages() { CPLPopErrorHandler(); }

void GdalMessages::handler(int err_class, int, const char* msg) {
  if (err_class == CE_Debug) return;
  auto* self = static_cast<GdalMessages*>(CPLGetErrorHandlerUserData());
  if (self && msg) self->messages_.emplace_back(msg);
}

std::string GdalMessages::take() {
  std::string out;
  for (const std::string& m : messages_) {
    if (!out.empty()) out += "; ";
    out += m;
  }
  messages_.clear();
  return out;
}

}  // namespace citymorph::io
