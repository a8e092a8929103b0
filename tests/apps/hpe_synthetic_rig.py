# A synthetic rig for the human-pose tests: four pinhole cameras (1920 x 1080, f 1500 px) on a
# ring 3 m out looking at the middle, people as columns of 17 joints, projected exactly.
# As a module: ring_calibration(), person(x, y), keypoints(camera, person).
# As a script, recorded detections of two people walking, 20 frames a second:
#   hpe_synthetic_rig.py OUTDIR FRAMES   -> OUTDIR/calibration.json (the seed's format) and
#                                           OUTDIR/detections/<camera>_<frame>.json
import json, math, os, sys


def ring_calibration():
    cams = {}
    for i in range(4):
        a = 2 * math.pi * i / 4 + 0.3
        c = [3.0 * math.cos(a), 3.0 * math.sin(a), 1.5]  # metres
        z = [-c[0], -c[1], 1.0 - c[2]]; n = math.sqrt(sum(v * v for v in z)); z = [v / n for v in z]
        x = [z[1], -z[0], 0.0]; n = math.sqrt(sum(v * v for v in x)); x = [v / n for v in x]
        y = [z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]]
        R = [x, y, z]
        t = [-sum(R[r][k] * c[k] for k in range(3)) for r in range(3)]
        cams["c%d" % i] = {"intrinsic": [[1500, 0, 960], [0, 1500, 540], [0, 0, 1]],
                           "extrinsic": [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0, 0, 0, 1]],
                           "distortion": [0, 0, 0, 0, 0], "resolution": [1920, 1080]}
    return cams


def person(px, py):
    """17 joints in mm: a column of points from the ankles (z 90) to the nose (z 1640)."""
    return [[px + 30 * math.sin(k), py + 30 * math.cos(k), 90 + k * 97] for k in range(17)]


def keypoints(cam, joints):
    """The joints (mm) as a camera sees them: [[u, v, 0.9], ...]."""
    R = [row[:3] for row in cam["extrinsic"][:3]]; t = [row[3] * 1000 for row in cam["extrinsic"][:3]]
    kp = []
    for X in joints:
        Xc = [sum(R[r][k] * X[k] for k in range(3)) + t[r] for r in range(3)]
        kp.append([1500 * Xc[0] / Xc[2] + 960, 1500 * Xc[1] / Xc[2] + 540, 0.9])
    return kp


if __name__ == "__main__":
    out, frames = sys.argv[1], int(sys.argv[2])
    os.makedirs(out + "/detections", exist_ok=True)
    cams = ring_calibration()
    json.dump(cams, open(out + "/calibration.json", "w"))
    for f in range(frames):
        people = [person(-400 + 5 * f, 100), person(500, -200 + 5 * f)]
        for name, cam in cams.items():
            ps = [{"keypoints": keypoints(cam, p), "box": [0, 0, 10, 10]} for p in people]
            json.dump({"camera": name, "frame": f, "stamp": f / 20.0, "people": ps}, open("%s/detections/%s_%d.json" % (out, name, f), "w"))
