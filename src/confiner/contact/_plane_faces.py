"""The points of a surface of quad9 faces at which the glass holds it (3D).

Node-to-plane constraints hold the nodes of a quad9 face on the glass but not the
face between them: where a soft cell's flank rolls onto the glass, a face with some
nodes on the glass and some above it dips below the plane between them (1.7e-3 D0 at
E_cell/E_gel = 0.1 on the default 3D mesh, docs/3d.md). Here the glass holds each
face's Bernstein control net (:func:`face_bernstein_samples`, the 3D form of 2D's
:func:`confiner.contact.bernstein_samples`): every control point q gets its own
constraint g_q = sum_k T_qk x_k,z - level >= 0
(:class:`confiner.contact.SampledPlaneContact` with ``dim = 3``), linear in the
face's 9 nodal z, so the contact's Hessian blocks are d2Phi T T^T, positive
semi-definite, and by the convex hull property no point of a face is below the
glass when none of its control points is. A grid of points on each face (the 3D
form of 2D's points along the edges) was measured against it and left out
(docs/3d.md, the glass under the 3D cell): with 9 x 9 points per face the Uzawa loop
stalled at E_cell/E_gel = 0.3, with 5 x 5 it left the surface 2.7e-4 D0 below the
glass between its points, in more Newton iterations.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.contact._plane_edges import SampledSurface
from confiner.fem._quad9 import NODE_XI, gauss_legendre_2d
from confiner.fem._quad9 import shape_functions as quad9_shape_functions

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Lagrange nodal values (s = -1, 0, 1) to the quadratic's Bernstein coefficients.
_TO_BERNSTEIN = np.array([[1.0, 0.0, 0.0], [-0.5, 2.0, -0.5], [0.0, 0.0, 1.0]])


def face_bernstein_samples(
    points: Array, faces: IntArray, net: IntArray | None = None
) -> SampledSurface:
    """The Bernstein control points of a surface of quad9 faces, as constrained points.

    A biquadratic face z(s, t) = sum_ij b_ij B_i(s) B_j(t) lies above the plane
    wherever its nine Bernstein coefficients do (the convex hull property, 2D's
    :func:`confiner.contact.bernstein_samples` in both directions): the corner nodes'
    values, b1 = 2 z_M - (z_A + z_B) / 2 of each edge, and the centre's
    4 z_C - sum z_mid + sum z_corner / 4. Each control point belongs to one node of
    the face (a corner, an edge's middle, the centre) and is shared by the faces that
    share that node, so there are as many constraints as the surface has nodes, none
    of them redundant on a flat contact zone. Each point's weight is the integral of
    its Bernstein function over its faces (4 x 4 Gauss points, on the curved face):
    with every multiplier equal to a pressure p the nodal forces are the faces'
    consistent ones. The price, as in 2D: a face that touches the glass between
    its nodes is held off it by its control net's distance below it.

    Parameters
    ----------
    points : ndarray, shape (n_points, 3)
        Reference node coordinates (D0).
    faces : ndarray of int, shape (F, 9)
        The faces' nodes in quad9 order, a conforming surface (no hanging nodes)
        unless ``net`` is given.
    net : ndarray of int, shape (F_net, 9), optional
        The faces of ``faces`` (the same rows, in any order) that carry the control
        net, a conforming part of the surface. Every other face is held at its
        nodes: each node not in ``net`` is a point of its own (``point_shape`` 1 at
        the node, its stencil the node repeated) weighted by its tributary area on
        those faces (:func:`confiner.contact.face_points`); a node on the border
        adds its share of them to its control point. Without it every face carries
        the net.

    Returns
    -------
    SampledSurface
        One point per surface node, whose pressure it reports (``node_point``; the
        edge and centre control points lie off the surface, near their node).

    Raises
    ------
    ValueError
        Where a node plays different roles in two faces of the net (a
        non-conforming surface), or a face of ``net`` is not one of ``faces``.

    Examples
    --------
    >>> import numpy as np
    >>> from confiner.fem._quad9 import NODE_XI
    >>> pts = np.column_stack([(NODE_XI + 1.0) / 2.0, np.zeros(9)])  # the unit square
    >>> s = face_bernstein_samples(pts, np.arange(9)[None, :])
    >>> (9 * s.weight).round(12).tolist()  # each Bernstein function's ninth
    [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    """
    faces = np.asarray(faces, dtype=np.int64)
    if net is not None:
        return _net_and_nodes(points, faces, np.asarray(net, dtype=np.int64))
    ix = np.rint(NODE_XI[:, 0] + 1.0).astype(np.int64)  # 1D index of each local node
    iy = np.rint(NODE_XI[:, 1] + 1.0).astype(np.int64)
    # Control point of local node a: the Lagrange coefficients T[ix_a] x T[iy_a].
    local_shape = _TO_BERNSTEIN[ix][:, ix] * _TO_BERNSTEIN[iy][:, iy]  # (9 points, 9 nodes)
    g, gw = gauss_legendre_2d(4)
    _, dN = quad9_shape_functions(g)
    X = points[faces]
    t1 = np.einsum("ga,fai->fgi", dN[:, :, 0], X)
    t2 = np.einsum("ga,fai->fgi", dN[:, :, 1], X)
    dA = np.linalg.norm(np.cross(t1, t2), axis=-1) * gw  # (F, gauss)
    t = 0.5 * (g + 1.0)
    bern_1d = [np.stack([(1 - c) ** 2, 2 * c * (1 - c), c**2], axis=1) for c in t.T]
    bern = bern_1d[0][:, ix] * bern_1d[1][:, iy]  # (gauss, 9 control points)
    per_face = dA @ bern  # (F, 9)
    if not is_conforming(faces):
        raise ValueError(
            "the faces do not conform: a node is a corner of one face and an edge's or "
            "a centre's node of another (hanging nodes)"
        )
    nodes, first, inverse = np.unique(faces.ravel(), return_index=True, return_inverse=True)
    weight = np.bincount(inverse.ravel(), weights=per_face.ravel(), minlength=len(nodes))
    face_of, local = np.divmod(first, 9)
    return SampledSurface(
        point_nodes=faces[face_of],
        point_shape=local_shape[local],
        weight=weight.astype(np.float64),
        size=np.sqrt(weight).astype(np.float64),
        node_point=nodes.astype(np.int64),
    )


def is_conforming(faces: IntArray) -> bool:
    """Whether every node of the quad9 ``faces`` plays one role (corner, edge's middle,
    centre) in all the faces it belongs to: no hanging nodes, so that
    :func:`face_bernstein_samples` can hold all of them by their control net.

    Examples
    --------
    >>> import numpy as np
    >>> is_conforming(np.arange(9)[None, :])
    True
    >>> # a second face whose corner is the first one's edge-middle node 4
    >>> is_conforming(np.array([np.arange(9), [4, 9, 10, 11, 12, 13, 14, 15, 16]]))
    False
    """
    faces = np.asarray(faces, dtype=np.int64)
    _, first, inverse = np.unique(faces.ravel(), return_index=True, return_inverse=True)
    role = np.minimum(np.arange(faces.size) % 9 // 4, 2)  # corner 0, edge 1, centre 2
    return bool(np.all(role == role[first][inverse.ravel()]))


def _net_and_nodes(points: Array, faces: IntArray, net: IntArray) -> SampledSurface:
    """The control net of the faces ``net`` and the nodes of the others (see
    :func:`face_bernstein_samples`)."""
    from confiner.contact._plane3d import face_points

    in_net = np.isin(faces[:, 8], net[:, 8])  # a quad9 face is its centre node's
    if in_net.sum() != len(net):
        raise ValueError("the net's faces must be faces of the surface")
    samples = face_bernstein_samples(points, net)
    rest = faces[~in_net]
    if len(rest) == 0:
        return samples
    nodal = face_points(points, rest)
    weight = samples.weight.copy()
    on_net = np.isin(nodal.nodes, samples.node_point)
    point_of = np.searchsorted(samples.node_point, nodal.nodes[on_net])  # node_point is sorted
    np.add.at(weight, point_of, nodal.weight[on_net])
    own_nodes, own_weight = nodal.nodes[~on_net], nodal.weight[~on_net]
    own_shape = np.zeros((len(own_nodes), 9))
    own_shape[:, 0] = 1.0
    weight = np.concatenate([weight, own_weight])
    return SampledSurface(
        point_nodes=np.concatenate([samples.point_nodes, np.repeat(own_nodes[:, None], 9, axis=1)]),
        point_shape=np.concatenate([samples.point_shape, own_shape]),
        weight=weight,
        size=np.sqrt(weight),
        node_point=np.concatenate([samples.node_point, own_nodes]),
    )
