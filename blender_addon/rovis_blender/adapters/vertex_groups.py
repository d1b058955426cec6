"""Vertex-group weights as arrays: one pass over the mesh, since Blender has no bulk read."""
import numpy as np


def group_weights(obj, names):
    """{name: float32 array of each vertex's weight in the group (0 outside it)}."""
    wanted = {obj.vertex_groups[name].index: name for name in names if name in obj.vertex_groups}
    weights = {name: np.zeros(len(obj.data.vertices), dtype=np.float32) for name in wanted.values()}
    if wanted:
        for v in obj.data.vertices:
            for g in v.groups:
                name = wanted.get(g.group)
                if name is not None:
                    weights[name][v.index] = g.weight
    return weights


def set_group(obj, name, weights):
    """Makes `name` hold `weights` (replacing a group of that name); returns the group."""
    if name in obj.vertex_groups:
        obj.vertex_groups.remove(obj.vertex_groups[name])
    group = obj.vertex_groups.new(name=name)
    for weight in np.unique(weights[weights > 0]):
        group.add([int(v) for v in np.flatnonzero(weights == weight)], float(weight), "REPLACE")
    return group
