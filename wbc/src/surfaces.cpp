// RSDF reader (mc_rtc's robot surface description). Only planar surfaces are used by the
// controller; the other kinds are skipped. Configure time only (tinyxml2 allocates).
#include "wbc/surfaces.hpp"

#include <tinyxml2.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "xml_numbers.hpp"

namespace wbc {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

__attribute__((format(printf, 4, 5))) SurfaceStatus report(char* message, int message_size,
                                                           SurfaceStatus s, const char* fmt, ...) {
  if (message != nullptr && message_size > 0) {
    char body[200];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(body, sizeof body, fmt, args);
    va_end(args);
    std::snprintf(message, static_cast<std::size_t>(message_size), "%s: %s", to_string(s), body);
  }
  return s;
}

using detail::parse_numbers;
using detail::rpy_to_matrix;

}  // namespace

int SurfaceSet::find(const char* name) const {
  for (int i = 0; i < surfaces.size(); ++i) {
    if (surfaces[i].name.equals(name)) return i;
  }
  return -1;
}

const char* to_string(SurfaceStatus status) {
  switch (status) {
    case SurfaceStatus::kOk:
      return "ok";
    case SurfaceStatus::kFileNotFound:
      return "file not found";
    case SurfaceStatus::kXmlError:
      return "XML error";
    case SurfaceStatus::kUnknownLink:
      return "unknown link";
    case SurfaceStatus::kBadNumber:
      return "bad number";
    case SurfaceStatus::kTooManySurfaces:
      return "too many surfaces";
    case SurfaceStatus::kTooManyPoints:
      return "too many points";
    case SurfaceStatus::kTooFewPoints:
      return "too few points";
    case SurfaceStatus::kDuplicateName:
      return "duplicate name";
    case SurfaceStatus::kTooManyFrames:
      return "too many frames";
  }
  return "unknown status";
}

// All surfaces of the file are checked before `model` and `set` are touched, so a failing file
// leaves both unchanged.
SurfaceStatus load_rsdf_file(const char* path, Model& model, SurfaceSet& set, char* message,
                             int message_size) {
  XMLDocument doc;
  const tinyxml2::XMLError xml_status = doc.LoadFile(path);
  if (xml_status == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
      xml_status == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
      xml_status == tinyxml2::XML_ERROR_FILE_READ_ERROR) {
    return report(message, message_size, SurfaceStatus::kFileNotFound, "cannot read '%s'", path);
  }
  if (xml_status != tinyxml2::XML_SUCCESS) {
    return report(message, message_size, SurfaceStatus::kXmlError, "%s line %d: %s", path,
                  doc.ErrorLineNum(), doc.ErrorStr());
  }
  const XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) {
    return report(message, message_size, SurfaceStatus::kXmlError, "%s: no <robot> element", path);
  }
  struct Pending {
    Surface surface;
    int body = 0;
    Isometry3 body_to_frame = Isometry3::Identity();
    int line = 0;
  };
  // Work on copies (heap: a SurfaceSet of pending surfaces is large for a stack frame).
  auto pending = std::make_unique<balance::FixedVector<Pending, kMaxSurfaces>>();
  for (const XMLElement* el = robot->FirstChildElement("planar_surface"); el != nullptr;
       el = el->NextSiblingElement("planar_surface")) {
    const int line = el->GetLineNum();
    const char* name = el->Attribute("name");
    const char* link = el->Attribute("link");
    if (name == nullptr || link == nullptr) {
      return report(message, message_size, SurfaceStatus::kXmlError,
                    "%s line %d: planar_surface without name or link", path, line);
    }
    Pending p;
    p.line = line;
    if (!p.surface.name.assign(name)) {
      return report(message, message_size, SurfaceStatus::kXmlError,
                    "%s line %d: surface name '%s' is too long", path, line, name);
    }
    bool taken = set.find(name) >= 0 || model.find_frame(name) >= 0;
    for (const Pending& q : *pending) taken = taken || q.surface.name.equals(name);
    if (taken) {
      return report(message, message_size, SurfaceStatus::kDuplicateName,
                    "%s line %d: surface '%s' already exists (as a surface or a frame)", path, line,
                    name);
    }
    const int link_frame = model.find_frame(link);
    if (link_frame < 0) {
      return report(message, message_size, SurfaceStatus::kUnknownLink,
                    "%s line %d: surface '%s' on link '%s', which is not a frame of the model",
                    path, line, name, link);
    }
    double xyz[3] = {0.0, 0.0, 0.0};
    double rpy[3] = {0.0, 0.0, 0.0};
    const XMLElement* origin = el->FirstChildElement("origin");
    if (origin != nullptr) {
      const char* t = origin->Attribute("xyz");
      const char* r = origin->Attribute("rpy");
      if ((t != nullptr && !parse_numbers(t, xyz, 3)) ||
          (r != nullptr && !parse_numbers(r, rpy, 3))) {
        return report(message, message_size, SurfaceStatus::kBadNumber,
                      "%s line %d: surface '%s': bad origin", path, origin->GetLineNum(), name);
      }
    }
    Isometry3 link_to_surface = Isometry3::Identity();
    // Same roll-pitch-yaw convention as URDF.
    link_to_surface.linear() = rpy_to_matrix(rpy[0], rpy[1], rpy[2]);
    link_to_surface.translation() = Vector3(xyz[0], xyz[1], xyz[2]);
    const Frame& f = model.frames[link_frame];
    p.body = f.body;
    p.body_to_frame = f.body_to_frame * link_to_surface;
    const XMLElement* points = el->FirstChildElement("points");
    if (points != nullptr) {
      for (const XMLElement* pt = points->FirstChildElement("point"); pt != nullptr;
           pt = pt->NextSiblingElement("point")) {
        double xy[2];
        if (!parse_numbers(pt->Attribute("xy"), xy, 2)) {
          return report(message, message_size, SurfaceStatus::kBadNumber,
                        "%s line %d: surface '%s': point xy=\"%s\"", path, pt->GetLineNum(), name,
                        pt->Attribute("xy") ? pt->Attribute("xy") : "(missing)");
        }
        if (!p.surface.points_m.push_back(Eigen::Vector2d(xy[0], xy[1]))) {
          return report(message, message_size, SurfaceStatus::kTooManyPoints,
                        "%s line %d: surface '%s' has more than %d points", path, line, name,
                        kMaxSurfacePoints);
        }
      }
    }
    if (p.surface.points_m.size() < 3) {
      return report(message, message_size, SurfaceStatus::kTooFewPoints,
                    "%s line %d: surface '%s' has %d points (at least 3)", path, line, name,
                    p.surface.points_m.size());
    }
    if (set.surfaces.size() + pending->size() >= kMaxSurfaces || !pending->push_back(p)) {
      return report(message, message_size, SurfaceStatus::kTooManySurfaces,
                    "%s line %d: surface '%s': more than %d surfaces", path, line, name,
                    kMaxSurfaces);
    }
  }
  if (model.frames.size() + pending->size() > kMaxFrames) {
    return report(message, message_size, SurfaceStatus::kTooManyFrames,
                  "%s: no room in the model for %d surface frames (%d of %d used)", path,
                  pending->size(), model.frames.size(), kMaxFrames);
  }
  for (Pending& p : *pending) {
    p.surface.frame = add_frame(model, p.surface.name.c_str(), p.body, p.body_to_frame);
    (void)set.surfaces.push_back(p.surface);  // room checked above
  }
  if (message != nullptr && message_size > 0) message[0] = '\0';
  return SurfaceStatus::kOk;
}

}  // namespace wbc
