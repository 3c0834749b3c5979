// Perspective projection of truncated cones and of a whole body of them:
// occluding boundaries, axes, image footprints, depth order and occlusion.
//
// The likelihood cues of Sidenbladh, Black & Fleet (ECCV 2000, Sec. 4;
// Sidenbladh & Black, IJCV 2003, Sec. 3) sample image points on the
// projected limbs: edge filters along the limb's occluding boundaries (with
// the boundary normal), ridge filters along its projected axis, and flow or
// appearance over the pixels it covers, skipping points that another limb
// hides. This header gives the geometry those cues need.
//
// Occluding boundary of a truncated cone (derivation)
// ---------------------------------------------------
// Let the cone have proximal centre p0, unit axis u, length L, radii r0, r1,
// slope k = (r1 - r0) / L, and let C be the camera centre, c = C - p0. A
// generator (a straight line on the side surface) is
//     p(s) = p0 + s u + (r0 + k s) n,   s in [0, L],
// for a unit n perpendicular to u. Its tangent vectors are d p / d s = u + k n
// and, around the axis, t = u x n; the vector n - k u is perpendicular to
// both and points out of the solid, so it is the outward surface normal
// (up to the factor 1 / sqrt(1 + k^2)), and it is the same all along the
// generator. The generator lies on the occluding contour iff its tangent plane
// contains C, i.e. (C - p(s)) . (n - k u) = 0. Expanding, the s terms cancel
// (s k - k s = 0), leaving
//     c . n = r0 + k (c . u) =: rho,
// where rho is the radius of the extended cone at the camera's axial
// position. Write c_perp = c - (c . u) u, d = |c_perp|, and let n make the
// angle phi with c_perp (so c . n = d cos phi):
//     cos phi = rho / d,
//     n(+-) = cos phi c_perp / d +- sin phi (u x c_perp) / d.
// Two generators when |rho| < d; none when |rho| >= d: the camera is inside the
// extended (double) cone, the cone is seen end-on, and its silhouette is the
// projection of one end disc (which contains the other's). The contour is the
// same whether or not the generator is visible elsewhere: the tangent plane
// through C is a supporting plane of the convex solid, so the whole generator
// segment from the proximal rim to the distal rim projects onto the boundary
// of the silhouette.
//
// In the image the tangent plane through C (the camera-frame origin) with
// normal N (camera frame) is the line N . (a, b, 1) = 0 in normalised
// coordinates; the solid lies where N . (a, b, 1) <= 0. Without distortion
// the line's outward unit normal in pixels is therefore
//     normal_px = normalise(N_x / fx, N_y / fy).
// With lens distortion the boundary is the image of the straight 3D generator
// under a non-linear map, a curve: callers that need exact boundary points
// sample the 3D generator and project each point (SampleBoundary does this,
// with the exact local outward normal  (diag(fx, fy) J_distort)^-T (N_x, N_y)).
// start_px, end_px and normal_px are then the chord and its outward normal.
//
// Ordering: boundaries[0] is n(+), on the side of the plane through C and the
// axis where (x - p0) . (u x c) > 0. In the image it lies to the right of the
// projected axis (proximal -> distal) as drawn with v pointing down, i.e.
// cross(axis_end_px - axis_start_px, boundary point - axis point) > 0.
//
// Footprint
// ---------
// The solid is the convex hull of its two end discs, and central projection
// maps the convex hull of points in front of the camera to the convex hull of
// their images, so the silhouette (without distortion) is the convex hull of
// the two projected end circles (ellipses). FootprintPolygon samples each
// end circle with the circumscribed regular polygon (vertices at radius
// r / cos(pi / n)), whose projection contains the projected disc, and returns
// the convex hull: a convex polygon that contains the exact silhouette and
// exceeds its area by a relative O((pi / n)^2) (0.3% for n = 32). Under
// distortion the hull is taken in normalised coordinates and its edges are
// subdivided (pieces <= 4 px) before distortion: a simple polygon, close to
// but not exactly containing the distorted silhouette, and not necessarily
// convex.
//
// All functions are pure: thread-safe, no shared mutable state. Those with an
// output pointer reuse its storage, so a loop that keeps its output objects
// does not allocate after the first call.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "conetrack/body/body_model.h"
#include "conetrack/body/cone.h"
#include "conetrack/body/kinematics.h"
#include "conetrack/camera/camera.h"

namespace conetrack::camera {

// One occluding boundary of a cone: a generator from the proximal to the
// distal rim.
struct ConeBoundary {
  Eigen::Vector3d start_in_world = Eigen::Vector3d::Zero();   // on the proximal rim (mm)
  Eigen::Vector3d end_in_world = Eigen::Vector3d::Zero();     // on the distal rim (mm)
  Eigen::Vector3d normal_in_world = Eigen::Vector3d::Zero();  // outward unit surface normal
                                                              // along it, (n - k u) / sqrt(1 + k^2)
  Eigen::Vector2d start_px = Eigen::Vector2d::Zero();         // projection of start_in_world
  Eigen::Vector2d end_px = Eigen::Vector2d::Zero();           // projection of end_in_world
  Eigen::Vector2d normal_px = Eigen::Vector2d::Zero();  // outward unit normal of the line (chord)
                                                        // start_px -> end_px, away from the cone
};

struct ProjectedCone {
  // Every point of the solid has camera depth > Camera::kMinDepth. The 2D
  // fields below (pixels, bbox) are set only when this is true; otherwise they
  // are zero and bbox is empty.
  bool in_front = false;
  // The camera is outside the extended cone (|rho| < d above), so the two
  // occluding boundaries exist; their 3D fields are set whenever this is true.
  bool has_boundaries = false;
  std::array<ConeBoundary, 2> boundaries;
  Eigen::Vector2d axis_start_px = Eigen::Vector2d::Zero();  // projected proximal centre
  Eigen::Vector2d axis_end_px = Eigen::Vector2d::Zero();    // projected distal centre
  double depth = 0.0;                                       // camera z of the axis midpoint (mm)
  double min_depth = 0.0;                                   // smallest camera z over the solid (mm)
  double max_depth = 0.0;                                   // largest camera z over the solid (mm)
  // Pixel bounding box of the footprint. Exact without distortion (closed
  // form per end circle: the extremes of (A + B cos t + C sin t) / (D + E cos t
  // + F sin t)); under distortion, the box of the 32-gons circumscribing the
  // end circles, which contains the silhouette (up to the bending of a polygon
  // edge, << 0.1 px) and exceeds it by at most 0.5% of the circles' image radii.
  Eigen::AlignedBox2d bbox;
};

// The projection of `cone` (world, mm) in `camera`; see the header comment.
ProjectedCone ProjectCone(const Camera& camera, const body::TruncatedCone& cone);
// The same into *out, every field written (ProjectBody's form: no temporary).
void ProjectCone(const Camera& camera, const body::TruncatedCone& cone, ProjectedCone* out);

// `n` >= 2 image points evenly spaced along the 3D generator of `boundary`
// (start to end inclusive), each projected exactly (so they follow the curved
// boundary under distortion). If `normals_px` is non-null it receives the
// outward unit image normal of the boundary curve at each point. The cone
// must be in front of the camera.
void SampleBoundary(const Camera& camera, const ConeBoundary& boundary, int n,
                    std::vector<Eigen::Vector2d>* points_px,
                    std::vector<Eigen::Vector2d>* normals_px = nullptr);
std::vector<Eigen::Vector2d> SampleBoundary(const Camera& camera, const ConeBoundary& boundary,
                                            int n);

// The image footprint of `cone` (header comment): its vertices (px) in order
// of positive signed area in (u, v) (clockwise as drawn with v down).
// `samples_per_circle` >= 3. Empty when the cone is not in front of the
// camera.
void FootprintPolygon(const Camera& camera, const body::TruncatedCone& cone, int samples_per_circle,
                      std::vector<Eigen::Vector2d>* polygon);
std::vector<Eigen::Vector2d> FootprintPolygon(const Camera& camera, const body::TruncatedCone& cone,
                                              int samples_per_circle = 32);

// Signed area (px^2) of a polygon by the shoelace formula.
double PolygonArea(const std::vector<Eigen::Vector2d>& polygon);

// Pixel centres (u, v) (integers) inside `polygon` (even-odd rule; half-open
// in u and v, so a centre on an edge shared by two polygons counts for one)
// and inside a width x height image, on the grid u, v = 0, stride, 2 stride,
// ... (stride >= 1; the grid is fixed to the image, so the same pixels are
// sampled whatever the polygon), row by row.
void PolygonPixels(const std::vector<Eigen::Vector2d>& polygon, int width, int height, int stride,
                   std::vector<Eigen::Vector2i>* pixels);

// Reusable buffers for FootprintPixels.
struct Footprint {
  std::vector<Eigen::Vector2d> polygon;  // FootprintPolygon (px)
  std::vector<Eigen::Vector2i> pixels;   // PolygonPixels of it in the camera's image
};
// The pixel centres a cone covers: FootprintPolygon then PolygonPixels.
void FootprintPixels(const Camera& camera, const body::TruncatedCone& cone, int samples_per_circle,
                     int stride, Footprint* footprint);

// A body projected in one camera.
struct ProjectedBody {
  std::vector<body::TruncatedCone> cones;                // per part, in the world (mm)
  // Per part, the pose it was projected from (what a cue needs to carry a
  // body-fixed point to another pose of the same part: the flow cue maps
  // x_in_world at t to world_from_part_{t-1} * part_from_world_t * x).
  std::vector<Eigen::Isometry3d> world_from_part;
  std::vector<ProjectedCone> parts;                      // per part
  body::Joints3d joints_in_world;                        // the 15 HumanEva joints (mm)
  Eigen::Matrix<double, 2, body::kNumJoints> joints_px;  // their pixels (0 where not in front)
  std::array<bool, body::kNumJoints> joint_in_front{};   // depth > Camera::kMinDepth
  // Part indices, nearest first by ProjectedCone::depth (camera z of the axis
  // midpoint; ties by index). A painter's order for drawing and for cues that
  // visit parts front to back; exact occlusion is IsOccluded.
  std::vector<int> depth_order;
};

// Projects every part (world_from_part from body::ForwardKinematics, one per
// part). Reuses `out`'s storage.
void ProjectBody(const Camera& camera, const body::BodyModel& model,
                 const std::vector<Eigen::Isometry3d>& world_from_part, ProjectedBody* out);
ProjectedBody ProjectBody(const Camera& camera, const body::BodyModel& model,
                          const std::vector<Eigen::Isometry3d>& world_from_part);
// ProjectBody for an `out` that already holds the projection of a body of
// which only the parts with bit p of `moved` set have changed world_from_part:
// those parts are projected again, the joints and the depth order
// recomputed, the other parts' cones and projections kept. The same result,
// bit for bit, as ProjectBody when the other parts' world_from_part are
// indeed unchanged (a partitioned sampler moves one limb at a time,
// tracker.h). Up to 64 parts.
void ReprojectParts(const Camera& camera, const body::BodyModel& model,
                    const std::vector<Eigen::Isometry3d>& world_from_part, uint64_t moved,
                    ProjectedBody* out);

// True if the segment from the camera centre to `x_in_world` (a point on part
// `part`'s surface, mm) enters the solid of another part before reaching the
// point, by more than `tolerance_mm` (so points on a surface shared with a
// neighbour at a joint are not self-hidden by rounding). The part itself is
// skipped: a cue samples the side of a cone that faces the camera. Parts whose
// bounding sphere misses the segment are rejected before body::IntersectRay.
bool IsOccluded(const ProjectedBody& body, const Camera& camera, int part,
                const Eigen::Vector3d& x_in_world, double tolerance_mm = 1.0);

}  // namespace conetrack::camera
