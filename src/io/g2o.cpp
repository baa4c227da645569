// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// write_g2o / read_g2o: the pose graph as g2o's VERTEX_SE3:QUAT and EDGE_SE3:QUAT lines, the
// information converted between ifs's left/rotation-first and g2o's right/translation-first errors.
#include <ifs/io/g2o.hpp>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ifs/core/error.hpp>
#include <ifs/core/pose.hpp>
#include <ifs/io/line_reader.hpp>
#include <ifs/io/tum_io.hpp>
#include <ifs/mapping/pose_graph_error.hpp>

namespace ifs {

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

constexpr const char* kVertexTag = "VERTEX_SE3:QUAT";
constexpr const char* kEdgeTag = "EDGE_SE3:QUAT";
constexpr const char* kNodeComment = "ifs_node";
constexpr const char* kEdgeComment = "ifs_edge";

/// The adjoint of T on xi = (omega, v): T exp(xi) T^-1 = exp(Ad xi), Ad = [R 0; [t]x R  R].
Matrix6 adjoint(const Pose& T) {
  const Eigen::Matrix3d R = T.linear();
  Matrix6 A = Matrix6::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.bottomRightCorner<3, 3>() = R;
  A.bottomLeftCorner<3, 3>() = skew(T.translation()) * R;
  return A;
}

/// P: ifs's xi = (omega, v) to g2o's e = (t, qvec) to first order, e = (v, omega / 2).
Matrix6 ifs_to_g2o_coordinates() {
  Matrix6 P = Matrix6::Zero();
  P.topRightCorner<3, 3>().setIdentity();
  P.bottomLeftCorner<3, 3>() = 0.5 * Eigen::Matrix3d::Identity();
  return P;
}

// With Z = T_from_to, ifs's error is xi = Ad(Z) xi_g (xi_g the right-perturbation error in
// (omega, v)) and xi_g = P^-1 e, so xi^T I xi = e^T (M^T I M) e with M = Ad(Z) P^-1.
Matrix6 information_to_g2o(const Information6& I, const Pose& Z) {
  const Matrix6 M = adjoint(Z) * ifs_to_g2o_coordinates().inverse();
  return M.transpose() * (0.5 * (I + I.transpose())) * M;
}
Information6 information_from_g2o(const Matrix6& I_g2o, const Pose& Z) {
  const Matrix6 M = ifs_to_g2o_coordinates() * adjoint(Z.inverse());
  return M.transpose() * I_g2o * M;
}

void write_pose(std::ostream& out, const Pose& T) {
  Eigen::Quaterniond q = pose_quaternion(T);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d t = T.translation();
  out << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w();
}

std::optional<EdgeKind> parse_edge_kind(const std::string& name) {
  for (const EdgeKind k : {EdgeKind::kOdometry, EdgeKind::kLocal, EdgeKind::kLoop, EdgeKind::kJoin})
    if (name == edge_kind_name(k)) return k;
  return std::nullopt;
}

/// The fields of one line of a g2o file, parsed with errors naming the file and the line.
class Fields {
 public:
  Fields(const std::string& path, std::size_t line, std::vector<std::string> fields)
      : path_(path), line_(line), f_(std::move(fields)) {}

  std::size_t size() const { return f_.size(); }
  const std::string& operator[](std::size_t i) const { return f_[i]; }

  void expect(std::size_t n, const std::string& what) const {
    if (f_.size() != n)
      fail(what + ": expected " + std::to_string(n - 1) + " values after the tag, found " +
           std::to_string(f_.size() - 1));
  }
  double number(std::size_t i) const {
    double v = 0.0;
    if (!detail::parse_double(f_[i], v)) fail("field " + std::to_string(i + 1) + ": expected a number, found '" + excerpt(f_[i]) + "'");
    return v;
  }
  long long integer(std::size_t i) const {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(f_[i].c_str(), &end, 10);
    if (f_[i].empty() || end != f_[i].c_str() + f_[i].size() || errno == ERANGE)
      fail("field " + std::to_string(i + 1) + ": expected a whole number, found '" + excerpt(f_[i]) + "'");
    return v;
  }
  /// x y z qx qy qz qw from field i on.
  Pose pose(std::size_t i) const {
    const Eigen::Vector3d t(number(i), number(i + 1), number(i + 2));
    const Eigen::Quaterniond q(number(i + 6), number(i + 3), number(i + 4), number(i + 5));
    if (!(q.norm() > 1e-12)) fail("the quaternion is zero");
    return make_pose(t, q);
  }
  [[noreturn]] void fail(const std::string& message) const { throw InputError(path_, message, line_); }

 private:
  const std::string& path_;
  std::size_t line_;
  std::vector<std::string> f_;
};

struct NodeComment {
  std::size_t frame_index = 0;
  double timestamp_s = 0.0;
  int segment = 0;
};

struct PendingEdge {
  long long from = 0, to = 0;
  std::size_t line = 0;
  PoseGraphEdge edge;
};

}  // namespace

void write_g2o(const std::string& path, const PoseGraph& g) {
  std::size_t active = 0;
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const PoseGraphEdge& e = g.edges[i];
    if (!e.active) continue;
    ++active;
    if (e.from >= g.nodes.size() || e.to >= g.nodes.size())
      throw InvalidArgument("write_g2o: edge " + std::to_string(i) + " (" + std::to_string(e.from) + " -> " +
                            std::to_string(e.to) + ") names a missing node (the graph has " +
                            std::to_string(g.nodes.size()) + " nodes)");
  }
  std::ofstream out(path);
  if (!out) throw OutputError(path, "cannot open for writing");
  out << std::setprecision(17);
  out << "# ifs pose graph, g2o format: " << g.nodes.size() << " nodes, " << active << " edges\n"
      << "# VERTEX_SE3:QUAT id x y z qx qy qz qw: T_world_camera of node id\n"
      << "# EDGE_SE3:QUAT from to x y z qx qy qz qw I11 I12 .. I66: T_from_to and the upper triangle of the\n"
      << "#   information of g2o's error (t, qvec) of T_from_to^-1 T_world_from^-1 T_world_to\n"
      << "# and ifs's fields g2o has no place for: " << kNodeComment << " id frame_index timestamp_s segment, "
      << kEdgeComment << " kind (for the edge that follows)\n";
  for (std::size_t k = 0; k < g.nodes.size(); ++k) {
    const PoseGraphNode& n = g.nodes[k];
    out << "# " << kNodeComment << ' ' << k << ' ' << n.frame_index << ' ' << n.timestamp_s << ' ' << n.segment << '\n'
        << kVertexTag << ' ' << k << ' ';
    write_pose(out, n.T_world_camera);
    out << '\n';
  }
  for (const PoseGraphEdge& e : g.edges) {
    if (!e.active) continue;
    out << "# " << kEdgeComment << ' ' << edge_kind_name(e.kind) << '\n'
        << kEdgeTag << ' ' << e.from << ' ' << e.to << ' ';
    write_pose(out, e.T_from_to);
    const Matrix6 I = information_to_g2o(e.information, e.T_from_to);
    for (int r = 0; r < 6; ++r)
      for (int c = r; c < 6; ++c) out << ' ' << I(r, c);
    out << '\n';
  }
  out.flush();
  if (!out) throw OutputError(path, "write failed");
}

PoseGraph read_g2o(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open g2o file");
  PoseGraph g;
  std::map<long long, std::size_t> index;  // vertex id -> node index
  std::vector<long long> ids;
  std::map<long long, NodeComment> node_comments;
  std::vector<PendingEdge> pending;
  EdgeKind next_kind = EdgeKind::kOdometry;  // from an ifs_edge comment, for the next edge
  bool have_next_kind = false;
  LineReader lines(in, LineReader::Comments::kKeep);
  for (std::string line; lines.next(line);) {
    const Fields f(path, lines.line_number(), detail::split_fields(line));
    if (is_comment_line(line)) {
      if (f.size() < 2 || f[0] != "#") continue;
      if (f[1] == kNodeComment) {
        if (f.size() != 6) f.fail(std::string(kNodeComment) + ": expected id frame_index timestamp_s segment");
        const long long frame = f.integer(3), segment = f.integer(5);
        if (frame < 0) f.fail(std::string(kNodeComment) + ": negative frame_index");
        node_comments[f.integer(2)] = {static_cast<std::size_t>(frame), f.number(4), static_cast<int>(segment)};
      } else if (f[1] == kEdgeComment) {
        const std::optional<EdgeKind> kind = f.size() == 3 ? parse_edge_kind(f[2]) : std::nullopt;
        if (!kind) f.fail(std::string(kEdgeComment) + ": expected one of odometry, local, loop, join");
        next_kind = *kind;
        have_next_kind = true;
      }
      continue;
    }
    if (f.size() == 0) f.fail("a line of separators only (expected a record)");  // (fuzzing found f[0] read here)
    if (f[0] == kVertexTag) {
      f.expect(9, kVertexTag);
      const long long id = f.integer(1);
      if (!index.emplace(id, g.nodes.size()).second) f.fail("vertex " + f[1] + " is defined twice");
      PoseGraphNode n;
      n.frame_index = id >= 0 ? static_cast<std::size_t>(id) : 0;
      n.T_world_camera = f.pose(2);
      g.nodes.push_back(n);
      ids.push_back(id);
    } else if (f[0] == kEdgeTag) {
      f.expect(31, kEdgeTag);
      PendingEdge p;
      p.from = f.integer(1);
      p.to = f.integer(2);
      p.line = lines.line_number();
      p.edge.T_from_to = f.pose(3);
      Matrix6 I_g2o;
      std::size_t k = 10;
      for (int r = 0; r < 6; ++r)
        for (int c = r; c < 6; ++c) I_g2o(r, c) = I_g2o(c, r) = f.number(k++);
      p.edge.information = information_from_g2o(I_g2o, p.edge.T_from_to);
      p.edge.kind = have_next_kind ? next_kind : p.to == p.from + 1 ? EdgeKind::kOdometry : EdgeKind::kLoop;
      have_next_kind = false;
      pending.push_back(p);
    } else if (f[0] != "FIX") {
      f.fail("unknown record '" + excerpt(f[0]) + "' (this reader knows " + kVertexTag + ", " + kEdgeTag + " and FIX)");
    }
  }
  for (PendingEdge& p : pending) {
    for (const long long id : {p.from, p.to})
      if (index.find(id) == index.end())
        throw InputError(path, "edge to vertex " + std::to_string(id) + ", which the file does not define", p.line);
    p.edge.from = index.at(p.from);
    p.edge.to = index.at(p.to);
    g.edges.push_back(p.edge);
  }
  for (std::size_t k = 0; k < g.nodes.size(); ++k) {
    const auto c = node_comments.find(ids[k]);
    if (c == node_comments.end()) continue;
    g.nodes[k].frame_index = c->second.frame_index;
    g.nodes[k].timestamp_s = c->second.timestamp_s;
    g.nodes[k].segment = c->second.segment;
  }
  return g;
}

}  // namespace ifs
