#!/usr/bin/env python3
"""Generate hand_models/dexhand.json, the open MANO-style right hand of dexgrasp.

Run: python3 hand_models/make_dexhand.py > hand_models/dexhand.json
(plain Python 3, no packages). The JSON is the source the library loads; this
script only documents how its numbers were chosen, so they can be changed and
regenerated.

Canonical frame (the MANO right-hand rest frame as used by manopth/smplx with
flat_hand_mean=True): wrist joint at the origin, fingers along -x, palmar side
facing -y, thumb toward +z. Units: metres, radians. Every joint's rest rotation
is the identity, so a joint's rotation is directly MANO's per-joint
axis-angle in the canonical axes.

Proportions: an adult hand of about 18.5 cm wrist-to-middle-tip and 8 cm palm
width (anthropometric means, rounded); they are our own numbers, not MANO's.
"""
import json
import math


def norm(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def scale(a, s):
    return [x * s for x in a]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def rnd(v):
    return [round(c, 6) for c in v]


PALMAR = [0.0, -1.0, 0.0]
joints = [{"name": "wrist", "parent": None, "origin": [0, 0, 0], "dofs": []}]
links = []

# finger: name, MCP position, phalanx lengths (proximal, middle, distal), radius, abduction limits
FINGERS = [
    ("index", [-0.088, 0.0, 0.025], [0.040, 0.024, 0.021], 0.0090, [-0.35, 0.30]),
    ("middle", [-0.090, 0.0, 0.005], [0.044, 0.028, 0.022], 0.0090, [-0.25, 0.25]),
    ("pinky", [-0.077, 0.0, -0.031], [0.033, 0.019, 0.019], 0.0075, [-0.45, 0.25]),
    ("ring", [-0.085, 0.0, -0.013], [0.041, 0.027, 0.021], 0.0085, [-0.30, 0.25]),
]
FLEX = [0.0, 0.0, 1.0]  # tip (-x) moves toward palmar (-y)
ABD = [0.0, 1.0, 0.0]  # tip (-x) moves toward the thumb (+z)

for name, mcp, lens, r, abd_lim in FINGERS:
    d = [-1.0, 0.0, 0.0]
    offsets = [mcp, scale(d, lens[0]), scale(d, lens[1])]
    dofs = [
        [
            {"name": f"{name}_mcp_abd", "axis": ABD, "limits": abd_lim, "open": 0.0},
            {"name": f"{name}_mcp_flex", "axis": FLEX, "limits": [-0.35, 1.6], "open": 0.25},
        ],
        [{"name": f"{name}_pip_flex", "axis": FLEX, "limits": [0.0, 1.9], "open": 0.3}],
        [{"name": f"{name}_dip_flex", "axis": FLEX, "limits": [0.0, 1.4], "open": 0.2}],
    ]
    parent = "wrist"
    for k in range(3):
        jn = f"{name}{k + 1}"
        joints.append({"name": jn, "parent": parent, "origin": rnd(offsets[k]), "dofs": dofs[k]})
        rk = r * (1.0 - 0.06 * k)
        # distal capsule stops one radius short of the tip so the rounded end is the tip
        length = lens[k] - (rk if k == 2 else 0.0)
        links.append(
            {
                "joint": jn,
                "finger": name,
                "shape": {"capsule": {"a": [0, 0, 0], "b": rnd(scale(d, length)), "radius": round(rk, 6)}},
                "palmar": PALMAR,
                "tip": rnd(scale(d, lens[k])) if k == 2 else None,
            }
        )
        parent = jn

# thumb: CMC near the wrist on the radial, palmar side
u = norm([-0.62, -0.30, 0.72])
e2 = norm(sub(PALMAR, scale(u, dot(PALMAR, u))))  # palmar, perpendicular to the thumb
e3 = cross(u, e2)
cmc = [-0.022, -0.010, 0.020]
tlens = [0.046, 0.032, 0.028]
tr = [0.0105, 0.0095, 0.0088]
tdofs = [
    [
        {"name": "thumb_cmc_abd", "axis": rnd(e3), "limits": [-0.3, 1.3], "open": 0.6},
        {"name": "thumb_cmc_flex", "axis": rnd(e2), "limits": [-0.5, 1.0], "open": 0.25},
        {"name": "thumb_cmc_twist", "axis": rnd(u), "limits": [-0.7, 0.7], "open": 0.0},
    ],
    [{"name": "thumb_mcp_flex", "axis": rnd(e3), "limits": [-0.2, 1.0], "open": 0.2}],
    [{"name": "thumb_ip_flex", "axis": rnd(e3), "limits": [-0.3, 1.4], "open": 0.2}],
]
toffs = [cmc, scale(u, tlens[0]), scale(u, tlens[1])]
parent = "wrist"
for k in range(3):
    jn = f"thumb{k + 1}"
    joints.append({"name": jn, "parent": parent, "origin": rnd(toffs[k]), "dofs": tdofs[k]})
    length = tlens[k] - (tr[k] if k == 2 else 0.0)
    links.append(
        {
            "joint": jn,
            "finger": "thumb",
            "shape": {"capsule": {"a": [0, 0, 0], "b": rnd(scale(u, length)), "radius": tr[k]}},
            "palmar": rnd(e2),
            "tip": rnd(scale(u, tlens[k])) if k == 2 else None,
        }
    )
    parent = jn

# palm: rounded box from the wrist to the MCP row, pinky to index edge
links.insert(
    0,
    {
        "joint": "wrist",
        "finger": "palm",
        "shape": {
            "rounded_box": {
                "center": [-0.047, 0.0, -0.003],
                "half_extents": [0.037, 0.006, 0.030],
                "radius": 0.008,
            }
        },
        "palmar": PALMAR,
        "tip": None,
    },
)

# MANO order: wrist, index, middle, pinky, ring, thumb (joints list above already follows it)
hand = {
    "name": "dexgrasp-open-hand-v1",
    "side": "right",
    "units": "metre, radian",
    "frame": "MANO right-hand canonical frame: wrist joint at origin, fingers -x, palm faces -y, thumb +z",
    "licence": "CC0-1.0 (our own numbers; not derived from MANO)",
    "joints": joints,
    "links": links,
    "contact_rule": {
        "doc": "candidates on every capsule: at axial fractions x angles (deg) about the palmar direction; palm: grid on its palmar face",
        "axial_fractions": [0.3, 0.65, 0.95],
        "angles_deg": [-50.0, 0.0, 50.0],
        "palm_grid": [3, 3],
    },
    "sphere_rule": {
        "doc": "spheres on capsule axes (spacing <= radius/2) and on the palm core faces; used for hand-into-object and self-penetration",
        "self_radius_factor": 0.85,
        "palm_grid": [6, 5],
    },
}
print(json.dumps(hand, indent=1))
