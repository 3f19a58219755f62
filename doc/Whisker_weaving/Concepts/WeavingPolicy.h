/*!
\ingroup PkgWhiskerWeavingConcepts
\cgalConcept

The concept `WeavingPolicy` describes the local rules of the weave (paper
§4.2): an object that `CGAL::Whisker_weaving::weave()` asks, before each
operation, whether it may be performed. The engine describes the operation
in an `CGAL::Whisker_weaving::Operation_profile` (its kind, the front faces
it consumes, how many of them are input-surface quads, the angles between
their normals, whether it would touch one hex twice or identify two surface
nodes, which rule sets are active) and the policy answers with a
`CGAL::Whisker_weaving::Decision`.

A rejected operation is rolled back with the whole cell collapse it belongs
to (the paper's kick-back) and the curve moves on; the rejection is counted
in `CGAL::Whisker_weaving::Weave_report::rejected_by_reason` under the
policy's reason and shown to the visitor
(`on_operation_rejected()`, see `WeaveVisitor`).

Every kind of operation is proposed: `Operation_kind::join`,
`Operation_kind::cross`, `Operation_kind::blind_chord`, and each glue of a
join cascade (`Operation_kind::auto_join`).

<b>Restart schedule.</b> The policy does not switch its rules off itself: the
engine does. When the weave gets stuck (curves that cannot be shrunk
with the rules in force), `weave()` (with `Weave_options::restarts`) restarts from the surface with
`Operation_profile::rules.geometry` false, then again with
`Operation_profile::rules.connectivity` false as well. A model should
therefore apply its geometric rules only when `p.rules.geometry` is true and
its connectivity rules only when `p.rules.connectivity` is true; a rule that
ignores both flags can make the weave fail on every attempt. The angles
`Operation_profile::min_normal_angle_deg` and
`Operation_profile::max_normal_angle_deg` (and `Operation_profile::normal`)
are only measured while the geometry rules are on; otherwise they are -1
(resp. zero vectors). When the policy type is exactly
`CGAL::Whisker_weaving::Null_weaving_policy`, both rule sets are off from the
start and there is a single attempt.

<b>Required and optional members.</b> `accept()` is required; a copy
constructor is required (the engine keeps a copy); `high_valence_threshold()`
is optional. The engine detects the optional member at compile time (C++17
detection idiom: is `policy.high_valence_threshold()` well formed on the
engine's non-`const` copy, and convertible to `int`?): a policy without it
runs with the high-valence rule off, exactly as if it returned 0.
`weave()` stops with a `static_assert` naming what is wrong when the policy is
not a class type, is not copy constructible, has no `accept()` callable with a
`const Operation_profile&` (or one whose result does not convert to
`Decision`), or declares a `high_valence_threshold` (a single, non-template
member) that cannot be called without arguments.

<b>Copies and state.</b> `weave()` takes the policy by `const` reference and
the engine stores and calls a copy: state kept in the policy object itself
(counters, logs) is not visible to the caller afterwards. Keep such state
behind a pointer or reference, or use a visitor.

\cgalHasModelsBegin
\cgalHasModels{CGAL::Whisker_weaving::Default_weaving_policy}
\cgalHasModels{CGAL::Whisker_weaving::Null_weaving_policy}
\cgalHasModelsEnd

\sa `WeaveVisitor`
\sa `CGAL::Whisker_weaving::weave()`
*/
class WeavingPolicy {
public:
  /// \name Creation
  /// @{

  /// copy constructor: the engine keeps its own copy of the policy
  WeavingPolicy(const WeavingPolicy& other);

  /// @}

  /// \name Operations
  /// @{

  /*!
  required: is asked before every operation of the weave, with the profile `p` of the
  operation about to be performed. Returns `Decision::accept()` to let it
  happen, or `Decision::reject(reason)` to veto it.

  The reason is a C string that must stay valid at least until `accept()` is
  called again (it is copied into the report and passed to the visitor right
  after the call): use a string literal. It must not be null.

  The call may be a member function that is not `const` (the engine calls
  it on its own, non-`const` copy), but the models of the package are
  `const`.
  */
  CGAL::Whisker_weaving::Decision accept(const CGAL::Whisker_weaving::Operation_profile& p) const;

  /*!
  optional: the threshold of the high-valence rule, 0 for off.

  The engine calls it (on its own copy) for every cell it considers while
  shrinking a curve, and does not cache the value: when it is positive and
  the front faces around the cell's node plus the hexes at that node exceed
  it, the cell is collapsed next whatever its size (otherwise a cell is
  collapsed only when it has no more sides than the current size bound).
  When the member is absent the rule is off, as with 0. Like `accept()`, it
  may be a member function that is not `const`.
  `Default_weaving_policy` returns its `high_valence` field (0 by default),
  `Null_weaving_policy` returns 0.
  */
  int high_valence_threshold() const;

  /// @}
};
