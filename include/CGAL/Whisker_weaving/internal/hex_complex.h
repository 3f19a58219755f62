// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_HEX_COMPLEX_H
#define CGAL_WHISKER_WEAVING_INTERNAL_HEX_COMPLEX_H

/// \file hex_complex.h
/// One topology kernel for the local operations on a `Hex_mesh` (issue 19):
/// the incidences node -> hexes and face -> hexes kept current while hexes
/// and nodes change, a journal that undoes a refused change exactly (instead
/// of a copy of the whole mesh), and defect counts kept current with the
/// change instead of a check of the whole mesh.
///
/// The design follows the topology kernel of OpenVolumeMesh in spirit: the
/// mesh arrays are the primary data, the incidences ("bottom-up"
/// incidences there) are derived data that every change goes through the
/// kernel to keep current, and they can be switched off for a change of most
/// of the mesh (there updating them hex by hex costs more than building them
/// again). Faces are not entities with handles here but node sets (sorted
/// 4-tuples), as everywhere else in the package: degenerate complexes (a face
/// in three hexes, a hex with a repeated node) are represented as they are.

#include <CGAL/Whisker_weaving/Hex_mesh.h>
#include <CGAL/Whisker_weaving/Quad_surface.h>
#include <CGAL/Whisker_weaving/internal/topology_defects.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#ifdef CGAL_WHISKER_WEAVING_CHECK_DEFECTS
#include <cstdio>
#include <cstdlib>
#endif
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

/// A hex complex over a `Hex_mesh` it refers to (and does not own).
///
/// **Incidences**, kept current under every change made through the members
/// below (changing the mesh's arrays directly while a `Hex_complex` refers to
/// it leaves them wrong):
///  - node -> the hexes having it (each hex once, increasing);
///  - face (its 4 nodes, sorted) -> the (hex, local face) pairs having it,
///    as `6 * hex + local face`, increasing (a hex with the face twice, a
///    degenerate one, is there twice);
///  - edge -> its hexes, on demand from the node's hexes.
///
/// They are built on first use (O(H), H hexes) and then updated with each
/// change in time proportional to the change; `defer_incidences()` drops them
/// until the next use. Both are functions of the mesh alone (sorted lists),
/// so after `rollback()` they are exactly those of the restored mesh.
///
/// **Journal**: `checkpoint()` marks the state, `rollback()` undoes every
/// change since (points, hexes, `origin`, `block`, `on_surface`, sizes,
/// incidences and counts are restored exactly), `commit()` keeps them and
/// forgets the journal. Nothing is recorded while no checkpoint is open and
/// topology is not tracked.
///
/// **Defect counts** (`defect_counts()`, a `Defect_counts` of which five
/// kinds are counted, the others staying 0), kept current by the changes
/// themselves (each change adjusts the counts of the hexes and faces it
/// touches): `non_distinct_sup_cells` (hexes with a repeated node),
/// `duplicate_hexes`, `faces_in_more_than_two_hexes` and, when the surface's
/// quads are given, `boundary_quads_not_in_surface` and
/// `surface_quads_missing_from_boundary`. Of the checks of
/// `check_hex_mesh(mesh, &surface, true)` these cover:
///  - "hex_with_repeated_node", "duplicate_hexes",
///    "face_in_more_than_two_hexes": the same counts;
///  - "boundary_does_not_conform_to_surface": the same counts but matched
///    **by node index** (surface node i is mesh node i, the package's
///    convention), where `check_hex_mesh()` matches by coordinates; they
///    differ when two nodes share a position or the surface's nodes are
///    numbered otherwise.
///
/// They do not cover: "node_index_out_of_range" (node indices in range are a
/// precondition here), "non_finite_coordinate", "no_hexes",
/// "hexes_meet_not_in_a_common_vertex_edge_or_face",
/// "edge_ring_not_a_cycle_or_path", "boundary_edge_not_in_two_boundary_quads",
/// "euler_characteristic", and the geometric checks (inverted hexes,
/// inconsistently oriented faces). The first four non-geometric ones (and the
/// covered ones again) are in `topology_counts()`, the counts of
/// `topology_defects()` kept current lazily after `track_topology()`.
///
/// Not thread-safe: the const queries may build the incidences.
class Hex_complex {
 public:
  /// A state of the complex `rollback()` can return to (from `checkpoint()`).
  struct Mark {
    /// journal length at the mark
    std::size_t entry = 0;
    /// index of the mark among the open ones
    std::size_t depth = 0;
    /// number of hexes at the mark
    std::size_t hexes = 0;
    /// the commit count at the mark (a mark dies with a commit)
    std::uint64_t epoch = 0;
  };

  /// A hex changed since a mark (`hex_changes_since()`).
  struct Hex_change {
    /// the hex index
    int hex = -1;
    /// false when the hex was appended since the mark
    bool existed = false;
    /// its nodes at the mark (when `existed`)
    std::array<int, 8> before{};
  };

  /// A complex over `mesh`, whose node indices must be in range. O(1): the
  /// incidences are built on first use.
  explicit Hex_complex(Hex_mesh& mesh) : m_(mesh) {}

  /// A complex over `mesh` whose boundary must be the quads `surface_quads`
  /// (node indices of `mesh`): their conformity is counted in
  /// `defect_counts()`. O(Q log Q) for Q quads.
  Hex_complex(Hex_mesh& mesh, const std::vector<std::array<int, 4>>& surface_quads) : m_(mesh) {
    surface_keys_.reserve(surface_quads.size());
    for (const auto& q : surface_quads) surface_keys_.push_back(sorted_quad(q));
    std::sort(surface_keys_.begin(), surface_keys_.end());
  }

  Hex_complex(const Hex_complex&) = delete;
  Hex_complex& operator=(const Hex_complex&) = delete;

  /// the mesh, read-only (change it through the members). O(1)
  const Hex_mesh& mesh() const { return m_; }
  /// number of nodes. O(1)
  std::size_t number_of_nodes() const { return m_.points.size(); }
  /// number of hexes. O(1)
  std::size_t number_of_hexes() const { return m_.hexes.size(); }

  // ------------------------------------------------------------------ incidences

  /// the hexes having node `v`, each once, increasing. O(1) (O(H) when the
  /// incidences must be built); valid until the next change
  const std::vector<int>& hexes_of_node(int v) const {
    ensure_nodes();
    return node_hexes_[static_cast<std::size_t>(v)];
  }

  /// the hexes having `(a, b)` as one of their 12 edges, increasing.
  /// O(k) for the k hexes at `a`
  std::vector<int> hexes_of_edge(int a, int b) const {
    std::vector<int> out;
    for (int h : hexes_of_node(a)) {
      const auto& c = m_.hexes[static_cast<std::size_t>(h)];
      for (const auto& e : hex_edges())
        if ((c[e[0]] == a && c[e[1]] == b) || (c[e[0]] == b && c[e[1]] == a)) {
          out.push_back(h);
          break;
        }
    }
    return out;
  }

  /// the number of (hex, local face) pairs whose face has the nodes `key`
  /// (sorted): 1 on the boundary, 2 inside, 0 when no hex has it. O(1) expected
  std::size_t face_size(const std::array<int, 4>& key) const {
    const Face_slot* s = find_face(key);
    return s ? static_cast<std::size_t>(s->n) : 0;
  }

  /// calls `f(hex, local_face)` for each hex face with the nodes `key`
  /// (sorted), by increasing `6 * hex + local_face`. O(1 + incidences) expected
  template <class F>
  void for_each_face_incidence(const std::array<int, 4>& key, F&& f) const {
    const Face_slot* s = find_face(key);
    if (!s) return;
    for (int i = 0; i < s->n; ++i) f(s->at(i) / 6, s->at(i) % 6);
  }

  /// the hexes having a face with the nodes `key` (sorted), each once,
  /// increasing. O(1 + incidences) expected
  std::vector<int> hexes_of_face(const std::array<int, 4>& key) const {
    std::vector<int> out;
    for_each_face_incidence(key, [&](int h, int) {
      if (out.empty() || out.back() != h) out.push_back(h);
    });
    return out;
  }

  /// the number of distinct faces (node sets) of the hexes. O(1) (O(H) when
  /// the incidences must be built)
  std::size_t number_of_faces() const {
    ensure_faces();
    return nfaces_;
  }

  /// the faces (sorted node sets) with more than two incidences ("faces in
  /// more than two hexes" of `defect_counts()`), increasing. O(1) when there
  /// is none (`defect_counts().faces_in_more_than_two_hexes` is 0), else O(F log F) for the
  /// F faces (a pass over them); O(H) when the incidences must be built
  std::vector<std::array<int, 4>> overfull_faces() const {
    ensure_faces();
    std::vector<std::array<int, 4>> out;
    if (counts_.faces_in_more_than_two_hexes == 0) return out;
    out.reserve(counts_.faces_in_more_than_two_hexes);
    for (const auto& kv : faces_)
      if (kv.second.n > 2) out.push_back(kv.first);
    std::sort(out.begin(), out.end());
    return out;
  }

  /// Drops the incidences (and the defect counts that come with them); they
  /// are built again on next use. For a change of most of the mesh (a
  /// boundary layer renumbers every hex), where updating them hex by hex
  /// costs more than one build. O(1) plus freeing them
  void defer_incidences() {
    nodes_ok_ = faces_ok_ = false;
    std::vector<std::vector<int>>().swap(node_hexes_);
    Face_map().swap(faces_);
  }

  // ------------------------------------------------------------------ changes

  /// Appends a node at `p` and returns its index; `mesh.on_surface` is first
  /// made as long as the points (false flags appended), then gets `on_surface`
  /// for it. O(1) amortised (O(N) once when `on_surface` was empty)
  int add_node(const Point_3d& p, bool on_surface = false) {
    const std::size_t v = m_.points.size();
    if (recording()) {
      Entry e = entry(Entry::node_added, static_cast<int>(v));
      e.a = static_cast<int>(m_.on_surface.size());
      e.b = v < m_.on_surface.size() ? m_.on_surface[v] : 0;
      journal_.push_back(e);
    }
    apply_add_node(p, on_surface);
    return static_cast<int>(v);
  }

  /// Moves node `v` to `p`. O(1)
  void set_point(int v, const Point_3d& p) {
    if (recording()) {
      Entry e = entry(Entry::point_set, v);
      e.point = m_.points[static_cast<std::size_t>(v)];
      journal_.push_back(e);
    }
    m_.points[static_cast<std::size_t>(v)] = p;
  }

  /// Sets the `on_surface` flag of node `v` (`mesh.on_surface` is first made
  /// as long as the points when shorter). O(1) (O(N) when it grows)
  void set_surface_flag(int v, bool flag) {
    const std::size_t i = static_cast<std::size_t>(v);
    if (recording()) {
      Entry e = entry(Entry::flag_set, v);
      e.a = static_cast<int>(m_.on_surface.size());
      e.b = i < m_.on_surface.size() ? m_.on_surface[i] : 0;
      journal_.push_back(e);
    }
    if (m_.on_surface.size() < m_.points.size()) m_.on_surface.resize(m_.points.size(), 0);
    m_.on_surface[i] = flag ? 1 : 0;
  }

  /// Appends the hex `nodes` (VTK order, indices in range) and returns its
  /// index; `origin` and `block`, when given, are appended to `mesh.origin`
  /// and `mesh.block` (the caller keeps those arrays aligned). O(k) for the
  /// k hexes at its smallest node (the duplicate count), O(1) expected per face
  int add_hex(const std::array<int, 8>& nodes, std::optional<std::uint8_t> origin = std::nullopt,
              std::optional<int> block = std::nullopt) {
    const int h = static_cast<int>(m_.hexes.size());
    if (recording()) {
      Entry e = entry(Entry::hex_added, h);
      e.a = origin ? 1 : 0;
      e.b = block ? 1 : 0;
      journal_.push_back(e);
    }
    apply_add_hex(nodes, origin, block);
    return h;
  }

  /// Replaces the nodes of hex `h` by `nodes`. O(k) for the k hexes at the
  /// smallest nodes before and after, O(1) expected per changed face
  void set_hex(int h, const std::array<int, 8>& nodes) {
    const auto& cur = m_.hexes[static_cast<std::size_t>(h)];
    if (cur == nodes) return;
    if (recording()) {
      Entry e = entry(Entry::hex_set, h);
      e.nodes = cur;
      journal_.push_back(e);
    }
    apply_set_hex(h, nodes);
  }

  /// Removes the last hex, and its entries of `mesh.origin` and `mesh.block`
  /// when those arrays have one for it (as long as the hexes). With
  /// `set_hex()` it removes any hex: move the last one into its place first.
  /// O(k) as `add_hex()`
  void remove_last_hex() {
    const std::size_t H = m_.hexes.size();
    assert(H > 0);
    const bool with_origin = m_.origin.size() == H, with_block = m_.block.size() == H;
    if (recording()) {
      Entry e = entry(Entry::hex_removed, static_cast<int>(H - 1));
      e.nodes = m_.hexes.back();
      e.a = with_origin ? m_.origin.back() : -1;
      e.b = with_block ? 1 : 0;
      e.c = with_block ? m_.block.back() : 0;
      journal_.push_back(e);
    }
    apply_remove_last_hex(with_origin, with_block);
  }

  // ------------------------------------------------------------------ journal

  /// Marks the current state for `rollback()`; marks nest. O(1) (plus
  /// bringing `topology_counts()` up to date when topology is tracked)
  Mark checkpoint() {
    if (tracking_) sync_topology();
    marks_.push_back(Mark_state{journal_.size(), topo_});
    Mark m;
    m.entry = journal_.size();
    m.depth = marks_.size() - 1;
    m.hexes = m_.hexes.size();
    m.epoch = epoch_;
    return m;
  }

  /// Undoes every change since `mark` (of this complex, not closed by a
  /// commit or an earlier rollback): the mesh, the incidences and the counts
  /// are exactly those at the mark. Closes `mark` and the marks taken after
  /// it. O(changes since the mark)
  void rollback(const Mark& mark) {
    assert(mark.epoch == epoch_ && mark.depth < marks_.size() && marks_[mark.depth].entry == mark.entry);
    while (journal_.size() > mark.entry) {
      undo(journal_.back());
      journal_.pop_back();
    }
    if (tracking_) {
      topo_ = marks_[mark.depth].topo;
      topo_entry_ = mark.entry;
      topo_hexes_ = m_.hexes.size();
    }
    marks_.resize(mark.depth);
    trim_journal();
  }

  /// Keeps every change, closes every mark and forgets the journal. O(1)
  /// (plus bringing `topology_counts()` up to date when topology is tracked)
  void commit() {
    if (tracking_) sync_topology();
    marks_.clear();
    journal_.clear();
    topo_entry_ = 0;
    ++epoch_;
  }

  /// The hexes whose nodes differ from those at `mark` (an open mark), with
  /// their nodes then, and the hexes appended since, by increasing index.
  /// O(changes since the mark)
  std::vector<Hex_change> hex_changes_since(const Mark& mark) const {
    assert(mark.epoch == epoch_ && mark.depth < marks_.size());
    return changes_since(mark.entry, mark.hexes);
  }

  // ------------------------------------------------------------------ defects

  /// The defect counts (see the class comment). O(1) (O(H) when the
  /// incidences must be built)
  Defect_counts defect_counts() const {
    ensure_faces();
    ensure_nodes();
    return counts_;
  }

  /// `defect_counts().total()`: 0 when none of the covered defects is
  /// there. O(1) as `defect_counts()`
  std::size_t defects() const { return defect_counts().total(); }

  /// Starts keeping `topology_counts()` current: `now` must be the counts
  /// of `topology_defects()` for the mesh now (e.g. the counts of a valid mesh
  /// for one `check_hex_mesh()` found valid, or `topology_defects(mesh)`).
  /// From then on every change is journalled until the counts are brought up
  /// to date. O(1)
  void track_topology(const Topology_defects& now) {
    tracking_ = true;
    topo_ = now;
    topo_entry_ = journal_.size();
    topo_hexes_ = m_.hexes.size();
  }

  /// The counts of `topology_defects()` for the mesh now (after
  /// `track_topology()`): the six topological kinds of `Topology_defects`
  /// and the Euler characteristic; `solid_euler_characteristic` stays that
  /// given. Counted again
  /// only around the changes since the last call, checkpoint or commit: the
  /// hexes with a node of a changed hex, as `topology_defects_after()` does,
  /// with the same numbers. O(size of that neighbourhood)
  const Topology_defects& topology_counts() {
    assert(tracking_);
    sync_topology();
    return topo_;
  }

 private:
  /// The hex faces (6 * hex + local face) with one node set, increasing;
  /// the first two inline (a face of a valid mesh has one or two: no
  /// allocation), and the number of surface quads with that node set.
  struct Face_slot {
    /// number of incidences
    int n = 0;
    /// number of surface quads with these nodes
    int surface = 0;
    /// the first two incidences
    std::array<int, 2> head{{0, 0}};
    /// the others (faces in more than two hexes only)
    std::vector<int> tail;
    /// the incidence `i` in increasing order. O(1)
    int at(int i) const { return i < 2 ? head[std::size_t(i)] : tail[std::size_t(i - 2)]; }
    /// inserts `x` in order. O(1), O(n) beyond two
    void insert(int x) {
      if (n < 2) {
        if (n == 1 && x < head[0]) {
          head[1] = head[0];
          head[0] = x;
        } else {
          head[std::size_t(n)] = x;
        }
        ++n;
        return;
      }
      if (x < head[1]) {  // x goes into the head; its largest moves to the tail
        const int carry = head[1];
        if (x < head[0]) {
          head[1] = head[0];
          head[0] = x;
        } else {
          head[1] = x;
        }
        x = carry;
      }
      tail.insert(std::lower_bound(tail.begin(), tail.end(), x), x);
      ++n;
    }
    /// removes `x` (there). O(1), O(n) beyond two
    void erase(int x) {
      if (n <= 2) {
        assert(head[0] == x || (n == 2 && head[1] == x));
        if (head[0] == x) head[0] = head[1];
        --n;
        return;
      }
      if (x == head[0] || x == head[1]) {  // the head closes up; the tail's first joins it
        if (x == head[0]) head[0] = head[1];
        head[1] = tail.front();
        tail.erase(tail.begin());
      } else {
        const auto it = std::lower_bound(tail.begin(), tail.end(), x);
        assert(it != tail.end() && *it == x);
        tail.erase(it);
      }
      --n;
    }
  };
  /// face key -> its incidences
  using Face_map = std::unordered_map<std::array<int, 4>, Face_slot, Index_array_hash>;

  /// One undoable change: the state it replaced.
  struct Entry {
    /// what changed
    enum Kind : std::uint8_t { node_added, point_set, flag_set, hex_added, hex_set, hex_removed };
    /// what changed
    Kind kind = node_added;
    /// the node or hex
    int index = -1;
    /// node_added, flag_set: old size of `on_surface` (a), old flag (b);
    /// hex_added: origin and block appended (a, b); hex_removed: its origin
    /// or -1 (a), block removed (b) and its value (c)
    int a = 0, b = 0, c = 0;
    /// hex_set, hex_removed: the hex before
    std::array<int, 8> nodes{};
    /// point_set: the position before
    Point_3d point{};
  };
  /// An open mark: where its changes start, and the topology counts then.
  struct Mark_state {
    /// journal length at the mark
    std::size_t entry;
    /// `topology_counts()` at the mark
    Topology_defects topo;
  };

  /// a journal entry of kind `k` for node or hex `index`. O(1)
  static Entry entry(Entry::Kind k, int index) {
    Entry e;
    e.kind = k;
    e.index = index;
    return e;
  }
  /// true when changes must be journalled: a mark is open, or the topology
  /// counts will need the state they replaced. O(1)
  bool recording() const { return !marks_.empty() || tracking_; }

  /// the sorted nodes of local face `lf` of `c`. O(1)
  static std::array<int, 4> face_key(const std::array<int, 8>& c, int lf) {
    return sorted_quad(hex_face_nodes(c, lf));
  }
  /// true when `c` has a node twice. O(1)
  static bool has_repeated_node(const std::array<int, 8>& c) {
    for (int i = 0; i < 8; ++i)
      for (int j = i + 1; j < 8; ++j)
        if (c[std::size_t(i)] == c[std::size_t(j)]) return true;
    return false;
  }
  /// true when `c` has node `v`. O(1)
  static bool has_node(const std::array<int, 8>& c, int v) { return std::find(c.begin(), c.end(), v) != c.end(); }
  /// true when corner `i` of `c` is the first with its node. O(1)
  static bool first_of_its_node(const std::array<int, 8>& c, int i) {
    return std::find(c.begin(), c.begin() + i, c[std::size_t(i)]) == c.begin() + i;
  }

  /// the slot of the face `key`, null when it has none. O(1) expected
  const Face_slot* find_face(const std::array<int, 4>& key) const {
    ensure_faces();
    const auto it = faces_.find(key);
    return it == faces_.end() ? nullptr : &it->second;
  }

  /// adds (sign 1) or removes (sign -1) the counts of the face `s`. O(1)
  void account(const Face_slot& s, int sign) const {
    auto add = [sign](std::size_t& c, long x) {
      if (x <= 0) return;
      if (sign > 0) c += static_cast<std::size_t>(x);
      else c -= static_cast<std::size_t>(x);
    };
    const long boundary = s.n == 1 ? 1 : 0;
    add(counts_.faces_in_more_than_two_hexes, s.n > 2 ? 1 : 0);
    add(counts_.boundary_quads_not_in_surface, boundary - s.surface);
    add(counts_.surface_quads_missing_from_boundary, s.surface - boundary);
    add(nfaces_, s.n > 0 ? 1 : 0);
  }
  /// adds the incidence to the face `key`, with its counts. O(1) expected
  void face_add(const std::array<int, 4>& key, int incidence) {
    Face_slot& s = faces_[key];
    account(s, -1);
    s.insert(incidence);
    account(s, 1);
  }
  /// removes the incidence from the face `key` (dropped when empty and not
  /// a surface quad), with its counts. O(1) expected
  void face_remove(const std::array<int, 4>& key, int incidence) {
    const auto it = faces_.find(key);
    assert(it != faces_.end());
    account(it->second, -1);
    it->second.erase(incidence);
    account(it->second, 1);
    if (it->second.n == 0 && it->second.surface == 0) faces_.erase(it);
  }

  /// 1 when another hex than `h` has the node multiset of `c` (the node
  /// lists current, listing `h` or not: it is skipped), else 0. O(k) for the
  /// k hexes at the smallest node of `c`
  std::size_t has_twin(int h, const std::array<int, 8>& c) const {
    std::array<int, 8> s = c;
    std::sort(s.begin(), s.end());
    for (int g : node_hexes_[static_cast<std::size_t>(s[0])]) {
      if (g == h) continue;
      const auto& d = m_.hexes[static_cast<std::size_t>(g)];
      if (!has_node(d, s[7])) continue;  // the quick rejection of almost all
      std::array<int, 8> t = d;
      std::sort(t.begin(), t.end());
      if (t == s) return 1;
    }
    return 0;
  }

  /// builds the node lists and the duplicate count when dropped. O(H)
  void ensure_nodes() const {
    if (nodes_ok_) return;
    node_hexes_.assign(m_.points.size(), {});
    for (std::size_t h = 0; h < m_.hexes.size(); ++h) {
      const auto& c = m_.hexes[h];
      for (int i = 0; i < 8; ++i)
        if (first_of_its_node(c, i)) node_hexes_[static_cast<std::size_t>(c[std::size_t(i)])].push_back(int(h));
    }
    std::unordered_set<std::array<int, 8>, Index_array_hash> seen;
    seen.reserve(m_.hexes.size() + 16);
    counts_.duplicate_hexes = 0;
    for (const auto& c : m_.hexes) {
      auto s = c;
      std::sort(s.begin(), s.end());
      if (!seen.insert(s).second) ++counts_.duplicate_hexes;
    }
    nodes_ok_ = true;
  }

  /// builds the face incidences and their counts when dropped. O(H + Q)
  /// expected for Q surface quads
  void ensure_faces() const {
    if (faces_ok_) return;
    faces_.clear();
    faces_.reserve(3 * m_.hexes.size() + surface_keys_.size() + 16);
    for (const auto& k : surface_keys_) faces_[k].surface++;
    for (std::size_t h = 0; h < m_.hexes.size(); ++h)
      for (int lf = 0; lf < 6; ++lf) faces_[face_key(m_.hexes[h], lf)].insert(int(6 * h) + lf);
    const std::size_t dup = counts_.duplicate_hexes;
    counts_ = Defect_counts();
    counts_.duplicate_hexes = dup;  // the node lists' count
    nfaces_ = 0;
    for (const auto& kv : faces_) account(kv.second, 1);
    for (const auto& c : m_.hexes)
      if (has_repeated_node(c)) ++counts_.non_distinct_sup_cells;
    faces_ok_ = true;
  }

  /// `add_node()` without the journal. O(1) amortised
  void apply_add_node(const Point_3d& p, bool flag) {
    const Point_3d q = p;  // p may be a point of the mesh
    const std::size_t v = m_.points.size();
    m_.points.push_back(q);
    if (m_.on_surface.size() < v) m_.on_surface.resize(v, 0);
    if (m_.on_surface.size() == v) m_.on_surface.push_back(flag ? 1 : 0);
    else m_.on_surface[v] = flag ? 1 : 0;
    if (nodes_ok_) node_hexes_.emplace_back();
  }

  /// `add_hex()` without the journal. As `add_hex()`
  void apply_add_hex(const std::array<int, 8> c, std::optional<std::uint8_t> origin, std::optional<int> block) {
    // c by value: it may be a hex of the mesh, which push_back() can move
    const int h = static_cast<int>(m_.hexes.size());
    m_.hexes.push_back(c);
    if (origin) m_.origin.push_back(*origin);
    if (block) m_.block.push_back(*block);
    if (faces_ok_) {
      for (int lf = 0; lf < 6; ++lf) face_add(face_key(c, lf), 6 * h + lf);
      if (has_repeated_node(c)) ++counts_.non_distinct_sup_cells;
    }
    if (nodes_ok_) {
      for (int i = 0; i < 8; ++i)
        if (first_of_its_node(c, i)) node_hexes_[static_cast<std::size_t>(c[std::size_t(i)])].push_back(h);
      counts_.duplicate_hexes += has_twin(h, c);
    }
  }

  /// `remove_last_hex()` without the journal. As `remove_last_hex()`
  void apply_remove_last_hex(bool with_origin, bool with_block) {
    const int h = static_cast<int>(m_.hexes.size()) - 1;
    const std::array<int, 8> c = m_.hexes.back();
    if (nodes_ok_) {
      counts_.duplicate_hexes -= has_twin(h, c);
      for (int i = 0; i < 8; ++i)
        if (first_of_its_node(c, i)) {
          auto& l = node_hexes_[static_cast<std::size_t>(c[std::size_t(i)])];
          assert(!l.empty() && l.back() == h);
          l.pop_back();  // the largest index: the last of each list
        }
    }
    if (faces_ok_) {
      for (int lf = 0; lf < 6; ++lf) face_remove(face_key(c, lf), 6 * h + lf);
      if (has_repeated_node(c)) --counts_.non_distinct_sup_cells;
    }
    m_.hexes.pop_back();
    if (with_origin) m_.origin.pop_back();
    if (with_block) m_.block.pop_back();
  }

  /// `set_hex()` without the journal. As `set_hex()`
  void apply_set_hex(int h, const std::array<int, 8> c) {  // c by value: it may be a hex of the mesh
    const std::size_t hi = static_cast<std::size_t>(h);
    const std::array<int, 8> old = m_.hexes[hi];
    if (nodes_ok_) counts_.duplicate_hexes -= has_twin(h, old);
    if (faces_ok_) {
      if (has_repeated_node(old)) --counts_.non_distinct_sup_cells;
      for (int lf = 0; lf < 6; ++lf) {
        const auto ko = face_key(old, lf), kn = face_key(c, lf);
        if (ko == kn) continue;
        face_remove(ko, 6 * h + lf);
        face_add(kn, 6 * h + lf);
      }
      if (has_repeated_node(c)) ++counts_.non_distinct_sup_cells;
    }
    if (nodes_ok_) {
      for (int i = 0; i < 8; ++i) {
        const int v = old[std::size_t(i)];
        if (!first_of_its_node(old, i) || has_node(c, v)) continue;
        auto& l = node_hexes_[static_cast<std::size_t>(v)];
        l.erase(std::lower_bound(l.begin(), l.end(), h));
      }
      for (int i = 0; i < 8; ++i) {
        const int v = c[std::size_t(i)];
        if (!first_of_its_node(c, i) || has_node(old, v)) continue;
        auto& l = node_hexes_[static_cast<std::size_t>(v)];
        l.insert(std::lower_bound(l.begin(), l.end(), h), h);
      }
    }
    m_.hexes[hi] = c;
    if (nodes_ok_) counts_.duplicate_hexes += has_twin(h, c);
  }

  /// restores the state `e` replaced (the last change). As the change
  void undo(const Entry& e) {
    const std::size_t i = static_cast<std::size_t>(e.index);
    switch (e.kind) {
      case Entry::node_added:
        m_.points.pop_back();
        if (static_cast<std::size_t>(e.a) > i) m_.on_surface[i] = static_cast<char>(e.b);
        else m_.on_surface.resize(static_cast<std::size_t>(e.a));
        if (nodes_ok_) node_hexes_.pop_back();
        break;
      case Entry::point_set:
        m_.points[i] = e.point;
        break;
      case Entry::flag_set:
        if (i < static_cast<std::size_t>(e.a)) m_.on_surface[i] = static_cast<char>(e.b);
        m_.on_surface.resize(static_cast<std::size_t>(e.a));
        break;
      case Entry::hex_added:
        apply_remove_last_hex(e.a != 0, e.b != 0);
        break;
      case Entry::hex_set:
        apply_set_hex(e.index, e.nodes);
        break;
      case Entry::hex_removed:
        apply_add_hex(e.nodes, e.a >= 0 ? std::optional<std::uint8_t>(static_cast<std::uint8_t>(e.a)) : std::nullopt,
                      e.b ? std::optional<int>(e.c) : std::nullopt);
        break;
    }
  }

  /// forgets the journal when no mark is open and the topology counts have
  /// nothing to catch up with. O(1)
  void trim_journal() {
    if (marks_.empty() && (!tracking_ || topo_entry_ == journal_.size())) {
      journal_.clear();
      topo_entry_ = 0;
    }
  }

  /// the hexes changed since journal entry `from`, when there were
  /// `hexes_then` hexes (see `hex_changes_since()`). O(entries since)
  std::vector<Hex_change> changes_since(std::size_t from, std::size_t hexes_then) const {
    std::vector<Hex_change> out;
    std::unordered_set<int> seen;
    for (std::size_t i = from; i < journal_.size(); ++i) {
      const Entry& e = journal_[i];
      if (e.kind != Entry::hex_set && e.kind != Entry::hex_removed) continue;
      // the first entry of a hex holds its nodes at `from`; hexes appended
      // since are listed below
      if (static_cast<std::size_t>(e.index) >= hexes_then || !seen.insert(e.index).second) continue;
      Hex_change c;
      c.hex = e.index;
      c.existed = true;
      c.before = e.nodes;
      if (static_cast<std::size_t>(c.hex) < m_.hexes.size() && m_.hexes[static_cast<std::size_t>(c.hex)] == c.before)
        continue;  // changed back
      out.push_back(c);
    }
    for (std::size_t h = hexes_then; h < m_.hexes.size(); ++h) {
      Hex_change c;
      c.hex = static_cast<int>(h);
      out.push_back(c);
    }
    std::sort(out.begin(), out.end(), [](const Hex_change& x, const Hex_change& y) { return x.hex < y.hex; });
    return out;
  }

  /// `hexes` as a mesh of their own, nodes renumbered (their topology only).
  /// O(size) expected
  static Hex_mesh sub_mesh(const std::vector<std::array<int, 8>>& hexes) {
    Hex_mesh sub;
    sub.hexes = hexes;
    std::unordered_map<int, int> id;
    id.reserve(8 * hexes.size() + 16);
    for (auto& c : sub.hexes)
      for (int& v : c) v = id.emplace(v, static_cast<int>(id.size())).first->second;
    sub.points.assign(id.size(), Point_3d{{0, 0, 0}});
    return sub;
  }

  /// Brings `topo_` up to date with the journal since `topo_entry_`: the
  /// argument and the numbers of `topology_defects_after()` (every count
  /// changes by as much as it does between the hexes with a node of a
  /// changed hex, before and after), with the hexes before taken from the
  /// journal instead of a copy of the mesh. O(that neighbourhood)
  void sync_topology() {
    if (topo_entry_ == journal_.size()) return;
    const std::vector<Hex_change> changes = changes_since(topo_entry_, topo_hexes_);
    const std::size_t Hb = topo_hexes_, Ha = m_.hexes.size();
    std::vector<int> key;
    for (const auto& c : changes) {
      if (c.existed) key.insert(key.end(), c.before.begin(), c.before.end());
      if (static_cast<std::size_t>(c.hex) < Ha) {
        const auto& now = m_.hexes[static_cast<std::size_t>(c.hex)];
        key.insert(key.end(), now.begin(), now.end());
      }
    }
    if (!key.empty()) {
      std::sort(key.begin(), key.end());
      key.erase(std::unique(key.begin(), key.end()), key.end());
      // the hexes (of before) with a node of `key`: an unchanged one has the
      // same nodes now, a changed one has only nodes of `key` now, a removed
      // one is in `changes`
      std::vector<int> region;
      for (int v : key)
        for (int h : hexes_of_node(v))
          if (static_cast<std::size_t>(h) < Hb) region.push_back(h);
      for (const auto& c : changes)
        if (c.existed && static_cast<std::size_t>(c.hex) >= Ha) region.push_back(c.hex);
      std::sort(region.begin(), region.end());
      region.erase(std::unique(region.begin(), region.end()), region.end());
      std::vector<std::array<int, 8>> before, after;
      for (int h : region) {
        const auto it = std::lower_bound(changes.begin(), changes.end(), h,
                                         [](const Hex_change& c, int x) { return c.hex < x; });
        const bool changed = it != changes.end() && it->hex == h && it->existed;
        before.push_back(changed ? it->before : m_.hexes[static_cast<std::size_t>(h)]);
        if (static_cast<std::size_t>(h) < Ha) after.push_back(m_.hexes[static_cast<std::size_t>(h)]);
      }
      for (std::size_t h = Hb; h < Ha; ++h) after.push_back(m_.hexes[h]);
      const Topology_defects b = internal::topology_defects(sub_mesh(before), 1);
      const Topology_defects a = internal::topology_defects(sub_mesh(after), 1);
      topology_defects_shift(topo_, topo_, b, a);  // the solid's Euler characteristic stays
#ifdef CGAL_WHISKER_WEAVING_CHECK_DEFECTS
      // a debugging check of the local count against the whole one
      if (!same_topology_counts(internal::topology_defects(m_), topo_)) {
        std::fprintf(stderr, "Hex_complex: local topology count differs from the whole one\n");
        std::abort();
      }
#endif
    }
    topo_entry_ = journal_.size();
    topo_hexes_ = Ha;
    trim_journal();
  }

  /// the mesh
  Hex_mesh& m_;
  /// the sorted node sets of the surface quads, sorted
  std::vector<std::array<int, 4>> surface_keys_;
  /// whether the node lists / the face incidences are current (else dropped)
  mutable bool nodes_ok_ = false, faces_ok_ = false;
  /// node -> its hexes, increasing
  mutable std::vector<std::vector<int>> node_hexes_;
  /// face -> its incidences
  mutable Face_map faces_;
  /// faces with at least one incidence
  mutable std::size_t nfaces_ = 0;
  /// the defect counts (duplicates with the node lists, the others with the faces)
  mutable Defect_counts counts_;
  /// the changes since the first open mark (or since the topology counts)
  std::vector<Entry> journal_;
  /// the open marks, oldest first
  std::vector<Mark_state> marks_;
  /// number of commits (marks of an earlier epoch are closed)
  std::uint64_t epoch_ = 0;
  /// whether `topology_counts()` is kept
  bool tracking_ = false;
  /// the topology counts of the mesh as of journal entry `topo_entry_`, when
  /// it had `topo_hexes_` hexes
  Topology_defects topo_;
  /// see `topo_`
  std::size_t topo_entry_ = 0;
  /// see `topo_`
  std::size_t topo_hexes_ = 0;
};

/// `for_each_non_simplicial_meet(mesh, f)` on the mesh of `cx`, with the
/// node -> hexes incidences and the face counts of `cx` instead of tables
/// built for the call: calls `f(h, g, common nodes)` for every pair of hexes
/// h < g that is a non-simplicial meet, in increasing order of h, then g.
/// O(H + pairs of hexes sharing a node) (plus O(H) when the incidences must
/// be built)
template <class F>
void for_each_non_simplicial_meet(const Hex_complex& cx, F&& f) {
  // a face of more than two hexes is rare: looked up only when there is one
  const bool any_overfull = cx.defect_counts().faces_in_more_than_two_hexes > 0;
  for_each_non_simplicial_meet_by(
      cx.mesh(), [&cx](int v) -> const std::vector<int>& { return cx.hexes_of_node(v); },
      [&cx, any_overfull](const std::array<int, 4>& key) { return any_overfull && cx.face_size(key) > 2; },
      std::forward<F>(f));
}

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif  // CGAL_WHISKER_WEAVING_INTERNAL_HEX_COMPLEX_H
