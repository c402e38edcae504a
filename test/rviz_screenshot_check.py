#!/usr/bin/python3
"""Screenshot checks of rviz under Xvfb: the framebuffer file Xvfb keeps with `-fbdir DIR` (XWD format,
DIR/Xvfb_screen0) read with numpy, no X client needed.

Usage: test/rviz_screenshot_check.py save FBFILE OUT.npy          copy the current frame
       test/rviz_screenshot_check.py compare BEFORE.npy FBFILE [--png OUT.png]

compare: BEFORE is rviz up with nothing received (the 3D view is the config's background 20;20;30), the
second frame after the bag played. Reference: the rviz config (rviz/amigo.rviz: background 20;20;30,
mesh colour 0.6 grey lit by rviz's default light, so its pixels are grey tones r ~ g ~ b) and the scene
(a 500 m asteroid seen from 28 m above amigo_1: the mesh fills most of the 3D view). Pass when
  - the frame is not blank: >= 20 distinct colours and not one colour on >= 99 % of the screen;
  - the 3D view changed: >= 20 % of the screen's pixels differ from BEFORE;
  - mesh-like grey pixels (40 <= value <= 225, channel spread <= 12) that were background before cover
    >= 10 % of the screen;
  - the robot model is drawn where the camera looks (the config orbits amigo_1/base_link, so the robot is
    at the 3D view's centre): >= 100 pixels of rviz's red for URDF links without a material (r > 120,
    g, b < 50; the planned path's 255;80;80 is excluded by g) within 60 px of the centre (the 1 m robot
    at 28 m: a ~30 px disc).
These bounds are far from both outcomes (measured with test/rviz_playback.sh on bennu_single_hop: 50 % of
the pixels changed, 49.5 % mesh grey, 419 robot-red pixels; the rviz window before any message: 0, 0, 0), so they tell a
drawn scene from an empty one without depending on the exact camera or lighting. Prints the figures;
exit 1 on a failure.
"""
import struct
import sys

import numpy as np


def read_xwd(path):
    data = open(path, "rb").read()
    hs = struct.unpack(">I", data[:4])[0]
    end = ">" if hs < 10000 else "<"
    h = struct.unpack(end + "25I", data[:100])
    header_size, version, fmt, depth, w, hgt = h[0], h[1], h[2], h[3], h[4], h[5]
    byte_order, bpp, bpl, ncolors = h[7], h[11], h[12], h[19]
    if version != 7 or fmt != 2 or bpp != 32:
        raise SystemExit("rviz_screenshot_check: %s: unsupported XWD (version %d, format %d, %d bpp; use -screen 0 WxHx24)"
                         % (path, version, fmt, bpp))
    off = header_size + 12 * ncolors
    px = np.frombuffer(data[off:off + bpl * hgt], dtype=np.uint8).reshape(hgt, bpl)[:, : 4 * w].reshape(hgt, w, 4)
    # 32-bit TrueColor, masks r 0xff0000 g 0xff00 b 0xff: LSBFirst bytes B G R X, MSBFirst X R G B
    rgb = px[:, :, [2, 1, 0]] if byte_order == 0 else px[:, :, [1, 2, 3]]
    return rgb.copy()


def grey(img):
    i = img.astype(int)
    spread = i.max(axis=2) - i.min(axis=2)
    v = i.mean(axis=2)
    return (spread <= 12) & (v >= 40) & (v <= 225)


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "save":
        np.save(sys.argv[3], read_xwd(sys.argv[2]))
        return 0
    if len(sys.argv) < 4 or sys.argv[1] != "compare":
        sys.stderr.write(__doc__)
        return 2
    before = np.load(sys.argv[2])
    after = read_xwd(sys.argv[3])
    if "--png" in sys.argv:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        plt.imsave(sys.argv[sys.argv.index("--png") + 1], after)
    n = after.shape[0] * after.shape[1]
    flat = after.reshape(-1, 3)
    cols, counts = np.unique(flat, axis=0, return_counts=True)
    fails = 0

    def check(ok, what):
        nonlocal fails
        print(("ok   " if ok else "FAIL ") + what)
        fails += 0 if ok else 1
    check(len(cols) >= 20 and counts.max() < 0.99 * n,
          "screenshot not blank: %d colours, the commonest on %.1f %% of the screen" % (len(cols), 100.0 * counts.max() / n))
    changed = np.any(after != before, axis=2).mean()
    check(changed >= 0.20, "3D view changed after the playback: %.1f %% of the pixels (>= 20 %%)" % (100 * changed))
    bg = np.all(np.abs(before.astype(int) - np.array([20, 20, 30])) <= 2, axis=2)
    mesh = (grey(after) & bg).mean()
    check(mesh >= 0.10, "mesh-grey pixels where the background was: %.1f %% of the screen (>= 10 %%)" % (100 * mesh))
    # the robot model at the view's focal point (amigo_1/base_link): the 3D view = the background box of BEFORE
    ys, xs = np.nonzero(bg)
    if len(xs):
        cy, cx = (ys.min() + ys.max()) // 2, (xs.min() + xs.max()) // 2
        box = after[max(cy - 60, 0):cy + 60, max(cx - 60, 0):cx + 60].astype(int)
        red = int(((box[:, :, 0] > 120) & (box[:, :, 1] < 50) & (box[:, :, 2] < 50)).sum())
    else:
        red = 0
    check(red >= 100, "robot model drawn: %d pixels of rviz's URDF default red within 60 px of the view centre (>= 100)" % red)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
