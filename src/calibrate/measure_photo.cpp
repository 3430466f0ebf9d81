// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a layout with markers and patch corners, and a photo of its print. Output: the L* of
// each patch on a face the photo sees square on.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "calibrate/calibrate.h"
#include "core/error.h"
#include "internal/marker_geometry.h"

namespace hatch3d::calibrate {
namespace {

using Point2 = std::array<double, 2>;
using Homography = Eigen::Matrix3d;

// The print's surfaces lie 15 degrees apart; the camera's fit is good to about 3.
constexpr double kSquareOnDeg = 10;
// With one face's markers only, judged from the homography's stretch: cos a is flat near 0, so
// the corners' pixel of noise reads as 10 degrees or more.
constexpr double kSquareOnOnePlaneDeg = 20;
// The face seen most square on is taken when the next is at least this much farther.
constexpr double kLeastAngleGap = 7.5;
constexpr double kLeastMarkerPx = 20;
constexpr std::size_t kLeastMarkersForCamera = 4;
constexpr double kLeastPxPerMm = 5;    // a 4 mm patch's middle half is then 10 px across
constexpr double kMostClipped = 0.02;  // of a patch's pixels
constexpr double kPi = 3.14159265358979323846;

double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point3 minus(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Point3 unit(const Point3& a) {
  const double n = std::sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

// A face's plane: mm from its first marker's top left corner, along the marker's top edge and
// down its left edge.
struct Plane {
  Point3 origin{}, e1{}, e2{};
  Point2 of(const Point3& p) const {
    const Point3 d = minus(p, origin);
    return {dot(d, e1), dot(d, e2)};
  }
};

Point2 map_point(const Homography& h, const Point2& p) {
  const Eigen::Vector3d q = h * Eigen::Vector3d(p[0], p[1], 1);
  return {q[0] / q[2], q[1] / q[2]};
}

// The similarity that moves points to their centroid at a mean distance of sqrt 2 (Hartley's
// normalisation, which keeps the DLT well conditioned).
Homography normalising(const std::vector<Point2>& points) {
  double cx = 0, cy = 0;
  for (const auto& p : points) cx += p[0], cy += p[1];
  cx /= static_cast<double>(points.size());
  cy /= static_cast<double>(points.size());
  double mean = 0;
  for (const auto& p : points) mean += std::hypot(p[0] - cx, p[1] - cy);
  mean /= static_cast<double>(points.size());
  const double s = mean > 0 ? std::sqrt(2.0) / mean : 1;
  Homography t;
  t << s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1;
  return t;
}

// The homography taking `from` to `to` (four or more pairs, no three of the from points on a
// line), least squares by the normalised DLT.
Homography homography(const std::vector<Point2>& from, const std::vector<Point2>& to) {
  const Homography tf = normalising(from), tt = normalising(to);
  Eigen::MatrixXd a(2 * from.size(), 9);
  for (std::size_t k = 0; k < from.size(); ++k) {
    const Point2 p = map_point(tf, from[k]), q = map_point(tt, to[k]);
    const auto r = static_cast<Eigen::Index>(2 * k);
    a.row(r) << -p[0], -p[1], -1, 0, 0, 0, q[0] * p[0], q[0] * p[1], q[0];
    a.row(r + 1) << 0, 0, 0, -p[0], -p[1], -1, q[1] * p[0], q[1] * p[1], q[1];
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(8);
  Homography h;
  h << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  return tt.inverse() * h * tf;
}

// How the homography stretches the plane at p: the singular values of its Jacobian (pixels per
// mm), largest first.
std::array<double, 2> stretch(const Homography& h, const Point2& p) {
  const Eigen::Vector3d q = h * Eigen::Vector3d(p[0], p[1], 1);
  Eigen::Matrix2d j;
  for (int c = 0; c < 2; ++c)
    for (int r = 0; r < 2; ++r) j(r, c) = (h(r, c) * q[2] - q[r] * h(2, c)) / (q[2] * q[2]);
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(j);
  return {svd.singularValues()[0], svd.singularValues()[1]};
}

Point3 cross(const Point3& a, const Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// A marker's outward normal: its corners run right and down as seen from outside.
Point3 outward_normal(const Marker& m) {
  const Point3 n = unit(cross(minus(m.corners[1], m.corners[0]), minus(m.corners[3], m.corners[0])));
  return {-n[0], -n[1], -n[2]};
}

// The camera (3 x 4, up to scale) taking `points` (mm) to `pixels`, least squares by the
// normalised DLT; the points must not lie on one plane. A pinhole camera, and an orthographic
// one as its limit.
Eigen::Matrix<double, 3, 4> camera_matrix(const std::vector<Point3>& points, const std::vector<Point2>& pixels) {
  Point3 c{0, 0, 0};
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)] += p[static_cast<std::size_t>(k)] / static_cast<double>(points.size());
  double mean = 0;
  for (const auto& p : points) mean += std::sqrt(dot(minus(p, c), minus(p, c))) / static_cast<double>(points.size());
  const double s = mean > 0 ? std::sqrt(3.0) / mean : 1;
  Eigen::Matrix4d t3 = Eigen::Matrix4d::Identity();
  t3.diagonal() << s, s, s, 1;
  t3.block<3, 1>(0, 3) << -s * c[0], -s * c[1], -s * c[2];
  const Homography t2 = normalising(pixels);
  Eigen::MatrixXd a(2 * points.size(), 12);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector4d x = t3 * Eigen::Vector4d(points[k][0], points[k][1], points[k][2], 1);
    const Point2 q = map_point(t2, pixels[k]);
    const auto r = static_cast<Eigen::Index>(2 * k);
    a.row(r) << x.transpose(), 0, 0, 0, 0, -q[0] * x.transpose();
    a.row(r + 1) << 0, 0, 0, 0, x.transpose(), -q[1] * x.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(11);
  Eigen::Matrix<double, 3, 4> p;
  p << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11];
  return t2.inverse() * p * t3;
}

Point2 project(const Eigen::Matrix<double, 3, 4>& p, const Point3& x) {
  const Eigen::Vector3d q = p * Eigen::Vector4d(x[0], x[1], x[2], 1);
  return {q[0] / q[2], q[1] / q[2]};
}

std::string number(double v, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

}  // namespace

PhotoMeasurement measure_photo(const Layout& layout, const texture::Photo& photo, const std::string& where) {
  if (layout.markers.empty())
    throw InputError(where, "the layout has no markers (written before calibrate print drew them?): measure its print with a colorimeter (--measurements), or print it again");
  const std::size_t pixel_count = photo.lightness.size();
  std::vector<std::uint8_t> grey(pixel_count);
  for (std::size_t k = 0; k < pixel_count; ++k) grey[k] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(photo.lightness[k], 0.0f, 1.0f)));
  PhotoMeasurement out;
  out.markers = find_markers(grey, photo.width, photo.height, where);
  const std::string size_text = std::to_string(photo.width) + " x " + std::to_string(photo.height) + " px";
  if (out.markers.empty()) {
    if (std::min(photo.width, photo.height) < 200)
      throw InputError(where, "no marker found: the photo is too small (" + size_text + "); the print's " +
                                  number(detail::kMarkerSide, 1) + " mm markers need " + number(kLeastMarkerPx, 0) +
                                  " px or more each");
    std::size_t clipped = 0;
    for (const auto c : photo.clipped) clipped += c;
    if (static_cast<double>(clipped) > 0.25 * static_cast<double>(pixel_count))
      throw InputError(where, "no marker found: the photo is overexposed (" + number(100.0 * static_cast<double>(clipped) / static_cast<double>(pixel_count), 0) +
                                  "% of its pixels clipped white); take it darker");
    throw InputError(where, "no marker found (" + size_text +
                                "): the calibration print's markers must be in the picture, sharp, lit evenly and at least " +
                                number(kLeastMarkerPx, 0) + " px across");
  }

  std::map<int, const Marker*> by_id;
  for (const Marker& m : layout.markers) by_id[m.id] = &m;
  std::map<std::string, std::vector<const Marker*>> on_face;
  for (const Marker& m : layout.markers) on_face[m.face].push_back(&m);
  // A marker found twice is one misread (or two prints in the picture): neither copy is used.
  std::map<int, int> times;
  for (const DetectedMarker& d : out.markers) {
    if (!by_id.count(d.id))
      throw InputError(where, "marker " + std::to_string(d.id) + " is not on this layout's print: is the photo of another print?");
    ++times[d.id];
  }
  out.markers.erase(std::remove_if(out.markers.begin(), out.markers.end(), [&](const DetectedMarker& m) { return times[m.id] > 1; }),
                    out.markers.end());
  if (out.markers.empty())
    throw InputError(where, "every marker found is in the photo twice: photograph one calibration print at a time");
  std::map<int, DetectedMarker> found;  // by id
  for (const DetectedMarker& d : out.markers) found.emplace(d.id, d);
  // Markers only a few pixels across are found with corners too rough to place the camera by.
  double side_px = 0;  // the largest marker side found
  for (const DetectedMarker& d : out.markers)
    for (std::size_t c = 0; c < 4; ++c)
      side_px = std::max(side_px, std::hypot(d.corners[(c + 1) % 4][0] - d.corners[c][0], d.corners[(c + 1) % 4][1] - d.corners[c][1]));
  if (side_px < kLeastMarkerPx)
    throw InputError(where, "the photo is too small: its markers are " + number(side_px, 0) + " px across, at least " +
                                number(kLeastMarkerPx, 0) + " are needed (come closer or use more pixels)");

  // Where the camera is. With markers found on faces that are not parallel, the camera matrix of
  // all their corners (DLT) places every face of the print in the photo, also one whose own
  // markers are not found (a top's, smeared by its skin lines), and gives each face's angle to
  // the line of sight exactly enough to tell the print's surfaces apart (15 degrees). With one
  // face's markers only (a scan, say), that face is rectified by its own markers and the stretch
  // of that homography tells its angle, with less precision. A marker found where the print does
  // not put it (its corners misread from a smeared print) is left out while at least four
  // markers on two faces remain; if the rest still do not fit, the layout is not this print's.
  const auto spans_two_faces = [&](const std::map<int, DetectedMarker>& markers) {
    std::vector<Point3> normals;
    for (const auto& [id, d] : markers) normals.push_back(outward_normal(*by_id[id]));
    for (const Point3& n : normals)
      if (dot(n, normals.front()) < std::cos(10 * kPi / 180)) return true;
    return false;
  };
  // Four markers at least: fewer (three, two of them on one face) leave the camera's distance
  // along the line of sight to the corners' noise.
  const bool spatial = found.size() >= kLeastMarkersForCamera && spans_two_faces(found);
  Eigen::Matrix<double, 3, 4> camera = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Vector4d centre_h = Eigen::Vector4d::Zero();
  double facing_sign = 1;
  const auto toward_camera = [&](const Point3& x) {
    const Point3 far{centre_h[0], centre_h[1], centre_h[2]};
    const double w = centre_h[3];
    // A camera at (nearly) infinity: only its direction is known, and its sign below.
    const Point3 d = std::abs(w) * 1e4 > std::sqrt(dot(far, far)) ? minus(Point3{far[0] / w, far[1] / w, far[2] / w}, x) : far;
    const Point3 u = unit(d);
    return Point3{facing_sign * u[0], facing_sign * u[1], facing_sign * u[2]};
  };
  // Markers left out of the camera because they did not fit the others (the worst error of each).
  std::vector<double> left_out_px;
  if (spatial) {
    for (;;) {
      std::vector<Point3> points;
      std::vector<Point2> pixels;
      for (const auto& [id, d] : found)
        for (std::size_t c = 0; c < 4; ++c) points.push_back(by_id[id]->corners[c]), pixels.push_back(d.corners[c]);
      camera = camera_matrix(points, pixels);
      double worst = 0;
      int worst_id = -1;
      for (const auto& [id, d] : found) {
        for (std::size_t c = 0; c < 4; ++c) {
          const Point2 q = project(camera, by_id[id]->corners[c]);
          const double e = std::hypot(q[0] - d.corners[c][0], q[1] - d.corners[c][1]);
          if (e > worst) worst = e, worst_id = id;
        }
      }
      if (worst <= 0.15 * side_px) break;
      std::map<int, DetectedMarker> rest = found;
      rest.erase(worst_id);
      if (rest.size() < kLeastMarkersForCamera || !spans_two_faces(rest))
        throw InputError(where, "the markers do not lie where the layout puts them (" + number(worst, 0) +
                                    " px off): is the layout of this print?");
      found = rest;
      left_out_px.push_back(worst);
      out.markers.erase(std::remove_if(out.markers.begin(), out.markers.end(), [&](const DetectedMarker& m) { return m.id == worst_id; }),
                        out.markers.end());
    }
    const Eigen::JacobiSVD<Eigen::Matrix<double, 3, 4>> svd(camera, Eigen::ComputeFullV);
    centre_h = svd.matrixV().col(3);
    // The faces whose markers were found face the camera.
    double sum = 0;
    for (const auto& [id, d] : found) sum += dot(toward_camera(by_id[id]->corners[0]), outward_normal(*by_id[id]));
    facing_sign = sum < 0 ? -1 : 1;
  }

  std::map<std::string, std::vector<const Patch*>> patches_on;
  for (const Patch& p : layout.patches)
    if (!p.face.empty()) patches_on[p.face].push_back(&p);

  // Each face the camera (or its own markers) places: how square on it is seen.
  struct Seen {
    PhotoFace face;
    Homography h;  // the face's plane (mm) -> the photo (pixels)
    Plane plane;
    const std::vector<const Marker*>* markers;
    const std::vector<const Patch*>* patches;
  };
  std::vector<Seen> seen;
  std::string missing;  // why a face with some of its markers found was left out
  for (const auto& [face, markers] : on_face) {
    const auto& face_patches = patches_on[face];
    PhotoFace f;
    f.face = face;
    for (const Marker* m : markers)
      if (found.count(m->id)) f.markers_found.push_back(m->id);
    if (face_patches.empty() || (!spatial && f.markers_found.empty())) continue;
    if (!spatial && f.markers_found.size() < markers.size()) {
      // Rectified by its own markers, a face needs all of them.
      for (const Marker* m : markers)
        if (!found.count(m->id) && missing.empty())
          missing = "marker " + std::to_string(m->id) + " on the " + face +
                    " face is not found (covered, in shadow, or outside the picture?): with markers on one face only "
                    "(or too few to place the camera), all of that face's rectify it";
      continue;
    }
    const Marker& first = *markers.front();
    const Plane plane{first.corners[0], unit(minus(first.corners[1], first.corners[0])), unit(minus(first.corners[3], first.corners[0]))};
    // The face's centre: the middle of its patches.
    Point2 centre{0, 0};
    for (const Patch* p : face_patches) {
      const Point2 c = plane.of(p->centre);
      centre[0] += c[0] / static_cast<double>(face_patches.size());
      centre[1] += c[1] / static_cast<double>(face_patches.size());
    }
    Homography h;
    if (spatial) {
      // The camera restricted to the face's plane: (u, v) -> origin + u e1 + v e2 -> pixels.
      Eigen::Matrix<double, 4, 3> on_plane;
      on_plane << plane.e1[0], plane.e2[0], plane.origin[0], plane.e1[1], plane.e2[1], plane.origin[1], plane.e1[2],
          plane.e2[2], plane.origin[2], 0, 0, 1;
      h = camera * on_plane;
      const Point3 at{plane.origin[0] + centre[0] * plane.e1[0] + centre[1] * plane.e2[0],
                      plane.origin[1] + centre[0] * plane.e1[1] + centre[1] * plane.e2[1],
                      plane.origin[2] + centre[0] * plane.e1[2] + centre[1] * plane.e2[2]};
      f.angle_deg = std::acos(std::clamp(dot(toward_camera(at), outward_normal(first)), -1.0, 1.0)) * 180 / kPi;
    } else {
      std::vector<Point2> from, to;
      for (const Marker* m : markers) {
        const auto it = found.find(m->id);
        if (it == found.end()) continue;
        for (std::size_t c = 0; c < 4; ++c) from.push_back(plane.of(m->corners[c])), to.push_back(it->second.corners[c]);
      }
      h = homography(from, to);
      double worst = 0;
      for (std::size_t k = 0; k < from.size(); ++k) {
        const Point2 q = map_point(h, from[k]);
        worst = std::max(worst, std::hypot(q[0] - to[k][0], q[1] - to[k][1]));
      }
      if (worst > 0.15 * side_px)
        throw InputError(where, "the markers on the " + face + " face do not lie where the layout puts them (" + number(worst, 0) +
                                    " px off): is the layout of this print?");
    }
    const auto s = stretch(h, centre);
    f.px_per_mm = std::sqrt(s[0] * s[1]);
    // A plane seen at angle a from square on is foreshortened by cos a across the line of sight.
    if (!spatial) f.angle_deg = std::acos(std::clamp(s[1] / s[0], 0.0, 1.0)) * 180 / kPi;
    seen.push_back({f, h, plane, &markers, &face_patches});
  }
  if (seen.empty()) throw InputError(where, missing.empty() ? "no face with patches has a marker found" : missing);
  // One face per photo: the print's faces lie at least 15 degrees apart, so only the one seen
  // most square on is measured, when it is within the limit and the next is clearly farther (a
  // camera placed from few or misread markers can put two faces near square on).
  std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) { return a.face.angle_deg < b.face.angle_deg; });
  const double limit = spatial ? kSquareOnDeg : kSquareOnOnePlaneDeg;
  Seen& best = seen.front();
  // Two markers or more that fit no camera the others place, and then no face square on: the
  // layout is another print's (a misread marker is one, and the rest still place the camera well).
  if (best.face.angle_deg > limit && left_out_px.size() >= 2)
    throw InputError(where, "the markers do not lie where the layout puts them (" + std::to_string(left_out_px.size()) +
                                " markers " + number(*std::min_element(left_out_px.begin(), left_out_px.end()), 0) +
                                " px or more off): is the layout of this print?");
  if (best.face.angle_deg > limit)
    throw InputError(where, "no face is seen square on: the nearest, " + best.face.face + ", at " + number(best.face.angle_deg, 0) +
                                " degrees (at most " + number(limit, 0) + "; photograph each face straight on)");
  if (seen.size() > 1 && seen[1].face.angle_deg - best.face.angle_deg < kLeastAngleGap)
    throw InputError(where, "the camera's place is uncertain: the " + best.face.face + " and " + seen[1].face.face +
                                " faces (15 degrees or more apart on the print) look " + number(best.face.angle_deg, 0) + " and " + number(seen[1].face.angle_deg, 0) +
                                " degrees from square on (too few markers found, or misread: a sharper photo, more light)");
  const std::string& face = best.face.face;
  PhotoFace& f = best.face;
  const Homography& h = best.h;
  const Plane& plane = best.plane;
  if (f.px_per_mm < kLeastPxPerMm)
    throw InputError(where, "the photo is too small: the " + face + " face is " + number(f.px_per_mm, 1) + " px per mm, at least " +
                                number(kLeastPxPerMm, 0) + " are needed (come closer or use more pixels)");
  f.measured = true;
  const auto& face_patches = *best.patches;
  const Homography to_plane = h.inverse();
  for (const Patch* p : face_patches) {
    // The middle half of the patch in each direction.
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (const Point3& c : p->corners) {
      const Point2 q = plane.of(c);
      u0 = std::min(u0, q[0]), u1 = std::max(u1, q[0]), v0 = std::min(v0, q[1]), v1 = std::max(v1, q[1]);
    }
    const double du = (u1 - u0) / 4, dv = (v1 - v0) / 4;
    u0 += du, u1 -= du, v0 += dv, v1 -= dv;
    PhotoPatch measured{p->id, face, {map_point(h, {u0, v0}), map_point(h, {u1, v0}), map_point(h, {u1, v1}), map_point(h, {u0, v1})}, 0};
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Point2& q : measured.region) x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
    if (x0 < 0 || y0 < 0 || x1 > photo.width || y1 > photo.height)
      throw InputError(where, "patch " + p->id + " lies outside the picture: the whole face must be in it");
    double sum = 0;
    std::size_t n = 0, n_clipped = 0;
    for (int j = static_cast<int>(std::floor(y0)); j < static_cast<int>(std::ceil(y1)); ++j) {
      for (int i = static_cast<int>(std::floor(x0)); i < static_cast<int>(std::ceil(x1)); ++i) {
        const Point2 q = map_point(to_plane, Point2{i + 0.5, j + 0.5});
        if (q[0] < u0 || q[0] > u1 || q[1] < v0 || q[1] > v1) continue;
        const std::size_t at = static_cast<std::size_t>(j) * static_cast<std::size_t>(photo.width) + static_cast<std::size_t>(i);
        sum += photo.lightness[at];
        n_clipped += photo.clipped[at];
        ++n;
      }
    }
    if (n == 0) throw InputError(where, "patch " + p->id + " covers no pixel of the photo");
    if (static_cast<double>(n_clipped) > kMostClipped * static_cast<double>(n))
      throw InputError(where, "the photo is overexposed: " + number(100.0 * static_cast<double>(n_clipped) / static_cast<double>(n), 0) +
                                  "% of patch " + p->id + "'s pixels are clipped white, so their light is not known (take it darker)");
    measured.lightness = sum / static_cast<double>(n);
    out.measurements.push_back({p->id, measured.lightness});
    out.patches.push_back(measured);
  }
  for (const Seen& other : seen) out.faces.push_back(other.face);
  return out;
}

}  // namespace hatch3d::calibrate
