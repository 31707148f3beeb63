#!/usr/bin/env python3
"""Writes the office occupancy map scenarios/maps/office.yaml + office.pgm (map_server format).

A 20 m x 12 m floor at 0.05 m per pixel: outer walls, a 2 m corridor along the middle (y 5..7 m),
four rooms on each side of it with 0.9 m doorways, and an open-plan room with a 2 m opening;
a few desks as solid blocks. Occupied pixels are 0 (black), free ones 254, as map_saver writes.

    /usr/bin/python3 scripts/make_office_map.py [OUTPUT_DIR]   # default scenarios/maps
"""
import pathlib
import sys

RESOLUTION = 0.05  # m per pixel
WIDTH_M, HEIGHT_M = 20.0, 12.0
WALL = 0.15  # m, wall thickness
FREE, OCCUPIED = 254, 0


def main() -> None:
    out_dir = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent / "scenarios" / "maps"
    w, h = round(WIDTH_M / RESOLUTION), round(HEIGHT_M / RESOLUTION)
    grid = [[FREE] * w for _ in range(h)]  # grid[row][col], row 0 at y = 0 (the bottom)

    def block(x0: float, y0: float, x1: float, y1: float, value: int = OCCUPIED) -> None:
        """Fills the rectangle [x0, x1] x [y0, y1] (m, map frame)."""
        c0, c1 = max(0, round(x0 / RESOLUTION)), min(w, round(x1 / RESOLUTION))
        r0, r1 = max(0, round(y0 / RESOLUTION)), min(h, round(y1 / RESOLUTION))
        for r in range(r0, r1):
            for c in range(c0, c1):
                grid[r][c] = value

    # Outer walls.
    block(0, 0, WIDTH_M, WALL)
    block(0, HEIGHT_M - WALL, WIDTH_M, HEIGHT_M)
    block(0, 0, WALL, HEIGHT_M)
    block(WIDTH_M - WALL, 0, WIDTH_M, HEIGHT_M)
    # The corridor's walls (y = 5 and y = 7) with doorways: (centre x, width) per room.
    corridor_lo, corridor_hi = 5.0, 7.0
    lower_doors = [(2.5, 0.9), (7.5, 0.9), (12.5, 0.9), (17.5, 2.0)]  # the last room: open plan
    upper_doors = [(2.5, 0.9), (7.5, 2.0), (12.5, 0.9), (17.5, 0.9)]
    for y, doors in ((corridor_lo - WALL, lower_doors), (corridor_hi, upper_doors)):
        x = 0.0
        for centre, width in doors:
            block(x, y, centre - width / 2, y + WALL)
            x = centre + width / 2
        block(x, y, WIDTH_M, y + WALL)
    # Walls between the rooms, every 5 m on both sides of the corridor.
    for x in (5.0, 10.0, 15.0):
        block(x - WALL / 2, 0, x + WALL / 2, corridor_lo)
        block(x - WALL / 2, corridor_hi, x + WALL / 2, HEIGHT_M)
    # Desks (0.8 m x 1.6 m) along the outer walls of some rooms.
    for x0 in (1.0, 11.0, 16.0):
        block(x0, 1.0, x0 + 1.6, 1.8)
    for x0 in (6.0, 16.5):
        block(x0, 10.2, x0 + 1.6, 11.0)

    out_dir.mkdir(parents=True, exist_ok=True)
    with open(out_dir / "office.pgm", "wb") as f:
        f.write(b"P5\n# fleetform office map (scripts/make_office_map.py)\n%d %d\n255\n" % (w, h))
        for r in reversed(range(h)):  # image row 0 is the top of the map
            f.write(bytes(grid[r]))
    (out_dir / "office.yaml").write_text(
        "# A small office (scripts/make_office_map.py): 20 m x 12 m, rooms off a 2 m corridor,\n"
        "# doorways 0.9 m and 2 m wide. ROS map_server format.\n"
        "image: office.pgm\n"
        f"resolution: {RESOLUTION}\n"
        "origin: [0.0, 0.0, 0.0]\n"
        "negate: 0\n"
        "occupied_thresh: 0.65\n"
        "free_thresh: 0.196\n"
        "mode: trinary\n")


if __name__ == "__main__":
    main()
