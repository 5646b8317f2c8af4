// Small helpers around GDAL shared by the readers and writers.
#pragma once

#include <string>
#include <vector>

namespace citymorph::io {

// Registers the GDAL drivers once per process.
void ensure_gdal();

// Collects the messages GDAL raises while it is alive instead of printing them.
class GdalMessages {
 public:
  GdalMessages();
  ~GdalMessages();
  GdalMessages(const GdalMessages&) = delete;
  GdalMessages& operator=(const GdalMessages&) = delete;

  bool empty() const { return messages_.empty(); }
  // All messages so far joined with "; ", and forgets them.
  std::string take();

 private:
  static void handler(int err_class, int err_no, const char* msg);
  std::vector<std::string> messages_;
};

}  // namespace citymorph::io
