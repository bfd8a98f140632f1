"""A side-by-side picture: a frame with its landmarks, and Pepper in the mapped pose
(a 3-D stick figure from common.pepper's forward kinematics)."""

from __future__ import annotations

import numpy as np

from common.joints import INDEX
from common.pepper import NECK_OFFSET, arms_fk, rot_x, rot_y, rot_z
from services.mimic.landmarks import BONES, PoseObs


def robot_points(angles: np.ndarray) -> dict[str, np.ndarray]:
    """Stick-figure polylines in a base frame (hips tilt the torso about the hip joint)."""
    hip = np.array([0.0, 0.0, -0.139])
    tilt = rot_x(angles[INDEX["HipRoll"]]) @ rot_y(angles[INDEX["HipPitch"]])

    def world(p: np.ndarray) -> np.ndarray:
        return hip + tilt @ (np.asarray(p) - hip)

    arms = arms_fk(angles)
    head_dir = rot_z(angles[INDEX["HeadYaw"]]) @ rot_y(angles[INDEX["HeadPitch"]]) @ np.array([0.08, 0, 0])
    neck = NECK_OFFSET
    head = neck + np.array([0, 0, 0.08])
    out = {
        "spine": np.stack([world(hip), world(np.array([0, 0, 0.0])), world(neck), world(head)]),
        "shoulders": np.stack([world(arms["L"].shoulder), world(arms["R"].shoulder)]),
        "gaze": np.stack([world(head), world(head + head_dir)]),
        "legs": np.stack([hip, hip + [0, 0, -0.35], hip + [0, 0, -0.68]]),
    }
    for s in "LR":
        a = arms[s]
        out[f"arm_{s}"] = np.stack([world(a.shoulder), world(a.elbow), world(a.wrist)])
    return out


def side_by_side(path: str, rgb: np.ndarray, obs: PoseObs | None, angles: np.ndarray, title: str = "") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(12, 5.2))
    ax = fig.add_subplot(1, 2, 1)
    ax.imshow(rgb)
    if obs is not None:
        h, w = rgb.shape[:2]
        px = obs.image[:, :2] * np.array([w, h])
        inside = np.all((obs.image[:, :2] >= 0) & (obs.image[:, :2] <= 1), axis=1)
        for a, b in BONES:
            ax.plot(px[[a, b], 0], px[[a, b], 1], "-", color="lime", lw=2)
        ok = (obs.visibility >= 0.5) & inside
        ax.scatter(px[ok, 0], px[ok, 1], s=12, c="yellow", zorder=3)
        ax.scatter(px[~ok, 0], px[~ok, 1], s=12, c="red", zorder=3)
        ax.set_xlim(0, w)
        ax.set_ylim(h, 0)
    ax.set_axis_off()
    ax.set_title("camera frame + landmarks (red: unseen)", fontsize=9)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    colors = {"arm_L": "C0", "arm_R": "C3"}
    for name, pts in robot_points(angles).items():
        ax3.plot(
            pts[:, 0],
            pts[:, 1],
            pts[:, 2],
            "-o",
            ms=3,
            lw=3,
            color=colors.get(name, "0.3"),
            label={"arm_L": "left arm", "arm_R": "right arm"}.get(name),
        )
    ax3.set_xlim(-0.4, 0.4)
    ax3.set_ylim(-0.4, 0.4)
    ax3.set_zlim(-0.9, 0.5)
    ax3.set_box_aspect((0.8, 0.8, 1.4))
    # look at the robot from the front, as the camera looks at the person
    ax3.view_init(elev=12, azim=25)
    ax3.set_xlabel("x fwd")
    ax3.set_ylabel("y left")
    ax3.legend(fontsize=8, loc="upper right")
    ax3.set_title("Pepper in the mapped pose (forward kinematics)", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
