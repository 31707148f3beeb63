"""The seeded random forest of scripts/make_forest_scenario.py (scenarios/forest.yaml) and
scripts/make_forest_goal.py (scenarios/forest-goal.yaml, studies/clutter.yaml): trunks (discs)
and rocks (convex polygons inscribed in their circle, every third obstacle), kept `gap` apart
surface to surface. Both scripts call forest(); its random draws are in a fixed order (radius,
x, y, then a rock's corner count and rotation), so the committed files regenerate byte for byte.
"""
import math
import random
from typing import Callable, List, Sequence, Tuple


def forest(count: int, seed: int, gap: float, radius: Tuple[float, float],
           x_range: Tuple[float, float], y_range: Tuple[float, float],
           rejected: Callable[[float, float, float], bool] = lambda x, y, r: False,
           max_tries: int = 100000) -> Tuple[List[str], int]:
    """Up to `count` obstacles as YAML flow mappings, and how many were placed. A candidate
    disc (x, y, r) is dropped when rejected(x, y, r) or when it comes within `gap` of one placed."""
    rng = random.Random(seed)
    placed: List[Tuple[float, float, float]] = []
    lines: List[str] = []
    tries = 0
    while len(placed) < count and tries < max_tries:
        tries += 1
        r = rng.uniform(*radius)
        x, y = rng.uniform(*x_range), rng.uniform(*y_range)
        if rejected(x, y, r):
            continue
        if any(math.hypot(x - px, y - py) - r - pr < gap for px, py, pr in placed):
            continue
        placed.append((x, y, r))
        if len(placed) % 3 == 0:
            n = rng.randint(4, 7)
            start = rng.uniform(0, 2 * math.pi)
            pts = [(x + r * math.cos(start + 2 * math.pi * k / n),
                    y + r * math.sin(start + 2 * math.pi * k / n)) for k in range(n)]
            lines.append("{polygon: [" + ", ".join(f"[{px:.3f}, {py:.3f}]" for px, py in pts) + "]}")
        else:
            lines.append(f"{{center: [{x:.3f}, {y:.3f}], radius: {r:.3f}}}")
    return lines, len(placed)


def yaml_list(lines: Sequence[str], indent: str = "    ") -> str:
    """The obstacles as a block sequence, one per line."""
    return "\n".join(indent + "- " + line for line in lines)
