"""onnxruntime's fused CPU operators in a step graph, for measurement (``hoov-edge bench export --fused``):
no profile uses them, since they gained 1-2 % of the step (docs/export.md).

``onnxruntime.transformers``' optimizer fuses nothing in the fused step (its patterns are BERT's), so this
module rewrites the two patterns the step has, exactly, with ``com.microsoft`` operators that onnxruntime's
CPU provider implements (docs/ContribOperators.md, docs/OperatorKernels.md):

* single-query cache attention: ``Reshape(q, (1, H, 1, dh))``, ``MatMul(q, Transpose(K, 0,1,3,2))``,
  ``Add(bias)``, ``Softmax(-1)``, ``MatMul(p, V)`` over the (1, H, S, dh) caches -> one
  ``MultiHeadAttention`` (query (1, 1, H*dh), key / value in BNSH, ``attention_bias`` (1, 1, 1, S),
  ``scale = 1`` because q is pre-scaled in the qkv weights);
* post-norm residual: ``Add(a, b)`` read only by ``LayerNormalization(axis -1)`` ->
  ``SkipLayerNormalization(a, b, gamma, beta)``.

Each rewrite is applied only where the pattern matches exactly (single readers, static shapes, the
attributes above); anything else is left as it is.
"""

from __future__ import annotations

import os
from collections import defaultdict

import numpy as np
import onnx
from onnx import helper, numpy_helper

MS_DOMAIN = "com.microsoft"


def _const(graph: onnx.GraphProto, name: str) -> np.ndarray | None:
    for i in graph.initializer:
        if i.name == name:
            return numpy_helper.to_array(i)
    for n in graph.node:
        if n.op_type == "Constant" and n.output[0] == name:
            for a in n.attribute:
                if a.name == "value":
                    return numpy_helper.to_array(a.t)
    return None


def _shapes(model: onnx.ModelProto) -> dict[str, tuple[int, ...]]:
    inferred = onnx.shape_inference.infer_shapes(model)
    g = inferred.graph
    out: dict[str, tuple[int, ...]] = {}
    for vi in [*g.input, *g.output, *g.value_info]:
        t = vi.type.tensor_type
        if t.HasField("shape") and all(d.HasField("dim_value") for d in t.shape.dim):
            out[vi.name] = tuple(int(d.dim_value) for d in t.shape.dim)
    for i in g.initializer:
        out[i.name] = tuple(int(d) for d in i.dims)
    return out


def _attr(node: onnx.NodeProto, name: str, default: object = None) -> object:
    for a in node.attribute:
        if a.name == name:
            return helper.get_attribute_value(a)
    return default


class _Graph:
    def __init__(self, model: onnx.ModelProto) -> None:
        self.model = model
        self.g = model.graph
        self.producer: dict[str, onnx.NodeProto] = {}
        self.readers: dict[str, list[onnx.NodeProto]] = defaultdict(list)
        for n in self.g.node:
            for o in n.output:
                self.producer[o] = n
            for i in n.input:
                self.readers[i].append(n)
        self.outputs = {o.name for o in self.g.output}

    def only_reader(self, tensor: str, op: str) -> onnx.NodeProto | None:
        r = self.readers.get(tensor, [])
        if len(r) == 1 and r[0].op_type == op and tensor not in self.outputs:
            return r[0]
        return None

    def made_by(self, tensor: str, op: str) -> onnx.NodeProto | None:
        n = self.producer.get(tensor)
        return n if n is not None and n.op_type == op else None


def fuse_cache_attention(model: onnx.ModelProto) -> int:
    """Single-query attention over BNSH caches -> ``com.microsoft.MultiHeadAttention``; returns the count."""
    shapes = _shapes(model)
    gr = _Graph(model)
    g = model.graph
    drop: set[int] = set()
    new_nodes: dict[int, list[onnx.NodeProto]] = {}
    n_fused = 0
    for sm in list(g.node):
        if sm.op_type != "Softmax" or _attr(sm, "axis", -1) not in (-1, 3):
            continue
        add = gr.made_by(sm.input[0], "Add")
        mm2 = gr.only_reader(sm.output[0], "MatMul")
        if (
            add is None
            or mm2 is None
            or mm2.input[0] != sm.output[0]
            or gr.only_reader(add.output[0], "Softmax") is None
        ):
            continue
        mm1 = gr.made_by(add.input[0], "MatMul")
        bias = add.input[1]
        if mm1 is None or gr.only_reader(mm1.output[0], "Add") is None:
            continue
        tr = gr.made_by(mm1.input[1], "Transpose")
        qr = gr.made_by(mm1.input[0], "Reshape")
        perm = _attr(tr, "perm", []) if tr is not None else []
        if tr is None or qr is None or not isinstance(perm, list) or perm != [0, 1, 3, 2]:
            continue
        if gr.only_reader(tr.output[0], "MatMul") is None or gr.only_reader(qr.output[0], "MatMul") is None:
            continue
        k, v, q2 = tr.input[0], mm2.input[1], qr.input[0]
        ks, vs, qs, bs = shapes.get(k), shapes.get(v), shapes.get(q2), shapes.get(bias)
        ms = shapes.get(mm2.output[0])
        if ks is None or vs is None or qs is None or bs is None or ms is None:
            continue
        if len(ks) != 4 or ks != vs or ks[0] != 1:
            continue
        _, heads, slots, dh = ks
        if qs != (1, heads * dh) or bs != (1, 1, 1, slots) or ms != (1, heads, 1, dh):
            continue
        out = gr.only_reader(mm2.output[0], "Reshape")
        if out is None:
            continue
        base = sm.name or sm.output[0]
        q3_shape = f"{base}/mha_q_shape"
        g.initializer.append(numpy_helper.from_array(np.array([1, 1, heads * dh], np.int64), q3_shape))
        q3, o3 = f"{base}/mha_q", f"{base}/mha_out"
        nodes = [
            helper.make_node("Reshape", [q2, q3_shape], [q3], name=f"{base}/mha_q_reshape"),
            helper.make_node(
                "MultiHeadAttention",
                [q3, k, v, "", "", bias],
                [o3],
                name=f"{base}/MultiHeadAttention",
                domain=MS_DOMAIN,
                num_heads=heads,
                scale=1.0,
            ),
        ]
        out.input[0] = o3
        idx = [i for i, n in enumerate(g.node) if n in (qr, tr, mm1, add, sm, mm2)]
        drop.update(idx)
        new_nodes[max(idx)] = nodes
        n_fused += 1
    if n_fused:
        _rebuild(model, drop, new_nodes)
    return n_fused


def fuse_skip_layernorm(model: onnx.ModelProto) -> int:
    """``Add`` + ``LayerNormalization`` -> ``com.microsoft.SkipLayerNormalization``; returns the count."""
    shapes = _shapes(model)
    gr = _Graph(model)
    g = model.graph
    drop: set[int] = set()
    new_nodes: dict[int, list[onnx.NodeProto]] = {}
    for i, ln in enumerate(g.node):
        if ln.op_type != "LayerNormalization" or len(ln.input) != 3 or len(ln.output) != 1:
            continue
        if _attr(ln, "axis", -1) != -1:
            continue
        add = gr.made_by(ln.input[0], "Add")
        if add is None or gr.only_reader(add.output[0], "LayerNormalization") is None:
            continue
        a, b = add.input
        sa, sb = shapes.get(a), shapes.get(b)
        if (
            sa is None
            or sa != sb
            or len(sa) not in (2, 3)
            or _const(g, a) is not None
            or _const(g, b) is not None
        ):
            continue
        gamma = shapes.get(ln.input[1])
        if gamma != (sa[-1],):
            continue
        eps = _attr(ln, "epsilon", 1e-5)
        if not isinstance(eps, float):
            continue
        node = helper.make_node(
            "SkipLayerNormalization",
            [a, b, ln.input[1], ln.input[2]],
            [ln.output[0]],
            name=(ln.name or ln.output[0]) + "/SkipLayerNorm",
            domain=MS_DOMAIN,
            epsilon=eps,
        )
        j = list(g.node).index(add)
        drop.update((i, j))
        new_nodes[i] = [node]
    if new_nodes:
        _rebuild(model, drop, new_nodes)
    return len(new_nodes)


def _rebuild(model: onnx.ModelProto, drop: set[int], new_nodes: dict[int, list[onnx.NodeProto]]) -> None:
    g = model.graph
    nodes: list[onnx.NodeProto] = []
    for i, n in enumerate(g.node):
        if i in new_nodes:
            nodes.extend(new_nodes[i])
        if i not in drop:
            nodes.append(n)
    del g.node[:]
    g.node.extend(nodes)
    if not any(o.domain == MS_DOMAIN for o in model.opset_import):
        model.opset_import.append(helper.make_opsetid(MS_DOMAIN, 1))


def fuse_step(model: onnx.ModelProto) -> dict[str, int]:
    """Both rewrites on a (fp32) step graph, in place; returns how many of each were made."""
    return {
        "MultiHeadAttention": fuse_cache_attention(model),
        "SkipLayerNormalization": fuse_skip_layernorm(model),
    }


def fuse_step_file(src: str | os.PathLike[str], dst: str | os.PathLike[str]) -> dict[str, int]:
    """:func:`fuse_step` from file ``src`` to ``dst`` (the ``hoov.*`` metadata kept as it is)."""
    model = onnx.load(str(src))
    counts = fuse_step(model)
    onnx.save_model(model, str(dst))
    return counts
