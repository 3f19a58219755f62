/*!
\ingroup PkgWhiskerWeavingConcepts
\cgalConcept

The concept `WeaveVisitor` describes the object that
`CGAL::Whisker_weaving::weave()` (and `CGAL::Whisker_weaving::make_hex_mesh()`,
which passes it on) informs of every stage of the weave: its start, each
operation the policy accepted or rejected, each cell collapse rolled back,
each shrunk curve, each restart and its end. It is used for progress reports
(the `whisker_weave` program prints its progress bar from `on_curve_done()`),
statistics and debugging.

<b>Every member is optional.</b> A model is any class type; it provides the
members it wants to hear about and nothing else (an empty `struct` is a
model). The engine detects each member at compile time (C++17 detection
idiom: is `visitor.on_xxx(args...)` well formed with the arguments the engine
passes?) and calls it only when it is there; a missing member costs nothing.
Deriving from `CGAL::Whisker_weaving::Weave_visitor_base`, whose members do
nothing, is allowed but not needed.

The members are called directly by name (no virtual function is involved) on
the visitor passed by non-`const` reference to `weave()`, so a visitor keeps
its state and the caller reads it afterwards. The return value of a member is
ignored.

<b>Mistakes are refused at compile time.</b> `weave()` stops with a
`static_assert` naming the member and the expected signature when the visitor
is not a class type, when it is `const`, or when it declares a member of one
of the names below (a single, non-template member) that cannot be called with
the arguments listed (a wrong number or type of parameters). A misspelt name
(`on_curve_don`) is not a member of the concept: it is never called.
Parameters may be taken by value or by `const` reference, and any type the
argument converts to is accepted (e.g. `int` for a `std::size_t`).

Order of the calls in one `weave()`: `on_started()` once; then, for each
attempt, `on_operation_accepted()` / `on_operation_rejected()` for every
proposed operation, `on_kicked_back()` for every cell collapse that is rolled
back, and `on_curve_done()` after each curve is shrunk; before each attempt
after the first, `on_restart()`; `on_finished()` once at the end.
`on_started()` is not called, but `on_finished()` is, when the surface is
refused (not a closed oriented 2-manifold).

\cgalHasModelsBegin
\cgalHasModels{CGAL::Whisker_weaving::Weave_visitor_base}
\cgalHasModelsEnd

\sa `WeavingPolicy`
\sa `CGAL::Whisker_weaving::weave()`
*/
class WeaveVisitor {
public:
  /// \name Notifications (all optional)
  /// @{

  /// the weave starts on a surface of `surface_quads` quads with `curves` loops
  void on_started(std::size_t surface_quads, std::size_t curves);

  /// the policy accepted the operation `p`; it is being performed. Operations
  /// of a cell collapse that is later kicked back have been reported here too.
  void on_operation_accepted(const CGAL::Whisker_weaving::Operation_profile& p);

  /// the policy rejected the operation `p` for `reason` (the policy's
  /// string); the cell collapse it belongs to is rolled back
  void on_operation_rejected(const CGAL::Whisker_weaving::Operation_profile& p, const char* reason);

  /// a cell collapse was kicked back (rolled back because one of its
  /// operations was rejected by the policy or could not be performed),
  /// removing the `operations_undone` hexes it had made. `curve` is the curve
  /// being shrunk, as the index of a surface loop: the representative of the
  /// curve, which differs from the `curve` of `on_curve_done()` when a glue
  /// merged two curves. Called once per cell counted in
  /// `CGAL::Whisker_weaving::Weave_report::kicked_back_cells`.
  void on_kicked_back(int curve, int operations_undone);

  /// the weave restarts from the surface (`attempt` = 1, then 2) with the rule
  /// sets `rules` (geometry off, then connectivity off too). With
  /// `Weave_options::relax_stuck_curves_only` it is also called, with
  /// `attempt` = 0 and the global rules, before each restart that relaxes the
  /// rules of the stuck curves only.
  void on_restart(int attempt, const CGAL::Whisker_weaving::Rule_state& rules);

  /// curve `curve` (an index of a surface loop) has been shrunk: `curves_done`
  /// of the `curves` loops are done in this attempt and the complex has
  /// `hexes` hexes. A loop merged by a glue with a curve already shrunk is
  /// counted in `curves_done` without a call of its own.
  void on_curve_done(int curve, std::size_t curves_done, std::size_t curves, std::size_t hexes);

  /// the weave is over: `complete` when the front is empty, `hexes` hexes in
  /// the resulting mesh
  void on_finished(bool complete, std::size_t hexes);

  /// @}
};
