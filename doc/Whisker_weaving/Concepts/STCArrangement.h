/*!
\ingroup PkgWhiskerWeavingConcepts

`STCArrangement` is the name of the conventions of the loop arrangement of a
closed quad surface (the spatial twist continuum of the surface, seed §2),
and of the one data type that holds it, `CGAL::Whisker_weaving::Surface_stc`
(the result of `CGAL::Whisker_weaving::compute_surface_stc()`).

<b>It is not a requirement on a template parameter.</b> No function of the
package takes an arrangement type as a template parameter:
`compute_surface_stc()` returns a `Surface_stc`, `simplify_loops()` and
`make_hex_mesh()` compute one for themselves, and the weave keeps the
arrangement of its advancing front in its own internal arrays. A class of
one's own with the same members cannot be passed anywhere; the members to
read are those of `Surface_stc`, `Surface_loop` and `Surface_cell`, listed on
their pages. This page only states the conventions they follow:

- *curves* (loops, dual chords), indexed `0 .. number_of_loops()-1`
  (`Surface_stc::loops`, each a `Surface_loop`);
- the *points* of each curve in order (`Surface_loop::quads`): a point is a
  quad, crossed by exactly two curve passes (the pass through its local edges
  0/2, pass 0, and the pass through 1/3, pass 1: `Surface_stc::quad_loops`,
  `Surface_stc::quad_positions`); a curve visits a point twice when it crosses
  itself there (`Surface_stc::self_intersection_quads`);
- the *cells* (`Surface_stc::cells`, each a `Surface_cell`): one per surface
  vertex, bounded by as many curve segments (sides) as the vertex has edges;
  side `i` runs from the `i`-th to the `(i+1)`-th quad around the vertex,
  counter-clockwise seen from outside;
- *left and right*: walking a curve through a quad entered by local edge `e`
  (counter-clockwise, outward oriented quads), the corners `e` and `e+3` (mod 4)
  are on its left and `e+1`, `e+2` on its right
  (`Surface_stc::left_corners()`, `Surface_stc::right_corners()`). A cell is
  to the right of a curve segment when its vertex is a right corner of the
  quads of that segment.

Local edge `e` of quad `q` joins `q[e]` to `q[(e+1)%4]`. A curve step leaves a
quad through local edge `(e+2)%4` and enters the neighbour across that edge.

\sa `CGAL::Whisker_weaving::Surface_stc`
\sa `CGAL::Whisker_weaving::compute_surface_stc()`
*/
class STCArrangement {};
