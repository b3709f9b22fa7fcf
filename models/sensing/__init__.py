"""Sensing of Chapter 4 (Section 4-2-1): a 2-D LiDAR, circles extracted from its scans.

* :class:`Lidar` with the presets :data:`RPLIDAR_A2` (the thesis's figures)
  and :data:`ROSBOT_GAZEBO` (the ROSbot's Gazebo model): exact ray-circle
  scans of a batch of vehicles (:meth:`Lidar.scan`);
* :class:`Extraction`: grouping, visibility and the circle of Eq. (4-2.4), in
  the manner of the obstacle_detector package;
* :func:`analytic_detections`: the same detections per circle in closed form
  (:func:`visible_arcs`: each circle's tangent angles and first and last ray);
  :func:`perfect_detections`: the true circles in range;
* :class:`Sensing`: one entry point choosing among the three;
* :class:`CircleTracker`: Kalman tracking of the detections;
* detections, the shared layout: ``(..., n_slots, 3)`` = ``(x, y, r)`` in the
  robot frame, NaN for empty slots; :func:`detections_to_world`,
  :func:`nearest_detection`.
"""

from models.sensing._analytic import VisibleArcs as VisibleArcs
from models.sensing._analytic import analytic_detections as analytic_detections
from models.sensing._analytic import visible_arcs as visible_arcs
from models.sensing._detections import detections_to_world as detections_to_world
from models.sensing._detections import nearest_detection as nearest_detection
from models.sensing._detections import perfect_detections as perfect_detections
from models.sensing._extraction import Extraction as Extraction
from models.sensing._lidar import ROSBOT_GAZEBO as ROSBOT_GAZEBO
from models.sensing._lidar import RPLIDAR_A2 as RPLIDAR_A2
from models.sensing._lidar import Lidar as Lidar
from models.sensing._sensing import Sensing as Sensing
from models.sensing._tracking import CircleTracker as CircleTracker
from models.sensing._tracking import TrackState as TrackState

__all__ = [
    "ROSBOT_GAZEBO",
    "RPLIDAR_A2",
    "CircleTracker",
    "Extraction",
    "Lidar",
    "Sensing",
    "TrackState",
    "VisibleArcs",
    "analytic_detections",
    "detections_to_world",
    "nearest_detection",
    "perfect_detections",
    "visible_arcs",
]
