"""Reading back the tools' PNG previews: the axes frames (their black spines) and the pixels drawn
inside them, so that a test can check what a picture shows, not only that a file was written."""

import numpy as np


def read_rgb(path):
    import matplotlib.image as mimg
    return np.asarray(mimg.imread(str(path)), dtype=float)[:, :, :3]


def dark(img):
    """Black and near-black pixels (spines, lines, text)."""
    return img.max(axis=2) < 0.35


def reddish(img, contrast=0.05):
    """Pixels where red stands out of green and blue (tab:red dots, also light ones drawn with alpha)."""
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    return (r - np.maximum(g, b)) > contrast


def axes_frames(img, min_len=80):
    """The rectangular axes frames of a matplotlib figure, left to right: [(left, right, top, bottom)]
    in pixel columns and rows of the spines.  A frame is a pair of long horizontal dark runs with the
    same ends, far apart, joined by dark columns at both ends."""
    dk = dark(img)
    runs = []
    for row in range(dk.shape[0]):
        d = np.diff(np.concatenate(([0], dk[row].astype(np.int8), [0])))
        for s, e in zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)):
            if e - s >= min_len:
                runs.append((int(s), int(e) - 1, row))
    groups = []
    for s, e, row in runs:
        for grp in groups:
            if abs(grp[0] - s) <= 3 and abs(grp[1] - e) <= 3:
                grp[2].append(row)
                break
        else:
            groups.append((s, e, [row]))
    frames = []
    for s, e, rows in groups:
        top, bottom = min(rows), max(rows)
        if bottom - top < min_len // 2:
            continue
        # the vertical spines: dark all the way from top to bottom (the runs may start at a tick)
        full = np.flatnonzero(dk[top:bottom + 1, s:e + 1].mean(axis=0) > 0.95) + s
        if len(full) >= 2 and full[-1] - full[0] >= min_len:
            frames.append((int(full[0]), int(full[-1]), top, bottom))
    return sorted(frames)


def to_pixels(frame, xlim, ylim, x, y):
    """Data coordinates (arrays) to (column, row) in the frame's pixels."""
    left, right, top, bottom = frame
    col = left + (np.asarray(x) - xlim[0]) / (xlim[1] - xlim[0]) * (right - left)
    row = bottom - (np.asarray(y) - ylim[0]) / (ylim[1] - ylim[0]) * (bottom - top)
    return col, row


def inside(mask, frame, margin=4):
    """(columns, rows) of the True pixels of mask strictly inside the frame (spines and ticks off)."""
    left, right, top, bottom = frame
    sub = mask[top + margin:bottom - margin + 1, left + margin:right - margin + 1]
    rows, cols = np.nonzero(sub)
    return cols + left + margin, rows + top + margin


def nearest(cols, rows, pcols, prows):
    """For each pixel (cols, rows) the distance in pixels to the nearest point (pcols, prows)."""
    if len(pcols) == 0:
        return np.full(len(cols), np.inf)
    d2 = (np.asarray(cols, float)[:, None] - np.asarray(pcols, float)[None, :]) ** 2 + \
         (np.asarray(rows, float)[:, None] - np.asarray(prows, float)[None, :]) ** 2
    return np.sqrt(d2.min(axis=1))
