"""The followers of Chapter 5: leader tracking, obstacle regions, formation shapes, the group.

* tracking in relative coordinates (Eq. 5-2.1 to 5-2.6):
  :func:`relative_position`, :func:`range_bearing`, :func:`relative_dynamics`,
  :class:`Barrier`, :class:`ObstacleBarrier`, :class:`LeaderTracking`.
"""

from models.formation._tracking import Barrier as Barrier
from models.formation._tracking import LeaderTracking as LeaderTracking
from models.formation._tracking import ObstacleBarrier as ObstacleBarrier
from models.formation._tracking import range_bearing as range_bearing
from models.formation._tracking import relative_dynamics as relative_dynamics
from models.formation._tracking import relative_position as relative_position

__all__ = [
    "Barrier",
    "LeaderTracking",
    "ObstacleBarrier",
    "range_bearing",
    "relative_dynamics",
    "relative_position",
]
