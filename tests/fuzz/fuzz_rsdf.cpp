// libFuzzer target: the RSDF surface loader (wbc/surfaces) on arbitrary text, against the
// bundled HRP-4 model (loaded once from the URDF named by -DFUZZ_RSDF_MODEL). The loader reads
// files only, so each input is written to a scratch file first. A crash, a sanitizer report or
// a broken property is a failure.
//
// Properties: an accepted file adds one model frame per surface, each surface with 3 to
// kMaxSurfacePoints finite points and a frame that exists.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "wbc/surfaces.hpp"
#include "wbc/urdf_loader.hpp"

namespace {

void require(bool condition) {
  if (!condition) __builtin_trap();
}

const wbc::Model& base_model() {
  static const std::unique_ptr<wbc::Model> model = [] {
    auto m = std::make_unique<wbc::Model>();
    if (wbc::load_urdf_file(FUZZ_RSDF_MODEL, *m) != wbc::UrdfStatus::kOk) {
      std::fprintf(stderr, "cannot load %s\n", FUZZ_RSDF_MODEL);
      std::abort();
    }
    return m;
  }();
  return *model;
}

const std::string& scratch_path() {
  static const std::string path =
      std::string(std::getenv("TMPDIR") != nullptr ? std::getenv("TMPDIR") : "/tmp") +
      "/fuzz_rsdf." + std::to_string(getpid()) + ".rsdf";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  require(f != nullptr);
  require(std::fwrite(data, 1, size, f) == size);
  require(std::fclose(f) == 0);
  auto model = std::make_unique<wbc::Model>(base_model());
  const int frames_before = model->frames.size();
  auto set = std::make_unique<wbc::SurfaceSet>();
  char message[256] = {};
  const wbc::SurfaceStatus status =
      wbc::load_rsdf_file(path.c_str(), *model, *set, message, sizeof message);
  std::remove(path.c_str());
  if (status != wbc::SurfaceStatus::kOk) {
    require(message[0] != '\0');
    return 0;
  }
  require(model->frames.size() == frames_before + set->surfaces.size());
  for (const wbc::Surface& s : set->surfaces) {
    require(s.frame >= 0 && s.frame < model->frames.size());
    require(s.points_m.size() >= 3 && s.points_m.size() <= wbc::kMaxSurfacePoints);
    for (const Eigen::Vector2d& p : s.points_m)
      require(std::isfinite(p.x()) && std::isfinite(p.y()));
  }
  return 0;
}
