"""The followers of Chapter 5: leader tracking, obstacle regions, formation shapes, the group.

* tracking in relative coordinates (Eq. 5-2.1 to 5-2.6):
  :func:`relative_position`, :func:`range_bearing`, :func:`relative_dynamics`,
  :class:`Barrier`, :class:`ObstacleBarrier`, :class:`LeaderTracking`;
* a follower's parameters (:class:`FollowerParameters`) and what it makes of
  its detected objects (:func:`follower_view`, :class:`FollowerView`): its
  target, possibly the wrong robot (Fig. 5-7b), the nearest obstacle and robot;
* the regions of Eq. (5-2.7) (:class:`Region`, :func:`region_of`,
  :func:`region_margins`, :func:`exit_width`, :data:`REGION_CROSSINGS`) and the commands:
  :func:`tracking_command` (5-2.5), :func:`avoidance_command` (Algorithm 2,
  Eq. 5-2.8), :func:`collision_command` (Section 5-2-2),
  :func:`follower_command` (all of them);
* Algorithm 2 as a hybrid automaton over the regions: :func:`region_automaton`;
* formation shapes (Fig. 5-6): :class:`FormationShape`, :data:`TRIANGLE`,
  :data:`SNAKE`;
* the group: a leader (:class:`LeaderMotion`, :func:`straight_line_leader`,
  :func:`sampled_path_leader` (the path of a 40 Hz run), or
  any :class:`~hybrid.SampledDataSystem`) and its followers,
  :class:`FormationGroup`, at 40 Hz on LiDAR (:meth:`FormationGroup.zoh`) or
  in continuous time (:meth:`FormationGroup.continuous`).
"""

from models.formation._automaton import region_automaton as region_automaton
from models.formation._control import avoidance_command as avoidance_command
from models.formation._control import collision_command as collision_command
from models.formation._control import follower_command as follower_command
from models.formation._control import tracking_command as tracking_command
from models.formation._group import FormationGroup as FormationGroup
from models.formation._identify import FollowerView as FollowerView
from models.formation._identify import follower_view as follower_view
from models.formation._leaders import LeaderMotion as LeaderMotion
from models.formation._leaders import sampled_path_leader as sampled_path_leader
from models.formation._leaders import straight_line_leader as straight_line_leader
from models.formation._parameters import FollowerParameters as FollowerParameters
from models.formation._regions import REGION_CROSSINGS as REGION_CROSSINGS
from models.formation._regions import Region as Region
from models.formation._regions import exit_width as exit_width
from models.formation._regions import region_margins as region_margins
from models.formation._regions import region_of as region_of
from models.formation._shapes import SNAKE as SNAKE
from models.formation._shapes import TRIANGLE as TRIANGLE
from models.formation._shapes import FormationShape as FormationShape
from models.formation._tracking import Barrier as Barrier
from models.formation._tracking import LeaderTracking as LeaderTracking
from models.formation._tracking import ObstacleBarrier as ObstacleBarrier
from models.formation._tracking import range_bearing as range_bearing
from models.formation._tracking import relative_dynamics as relative_dynamics
from models.formation._tracking import relative_position as relative_position
from models.formation._zoh import VIEW_NAMES as VIEW_NAMES

__all__ = [
    "REGION_CROSSINGS",
    "SNAKE",
    "TRIANGLE",
    "VIEW_NAMES",
    "Barrier",
    "FollowerParameters",
    "FollowerView",
    "FormationGroup",
    "FormationShape",
    "LeaderMotion",
    "LeaderTracking",
    "ObstacleBarrier",
    "Region",
    "avoidance_command",
    "collision_command",
    "exit_width",
    "follower_command",
    "follower_view",
    "range_bearing",
    "region_automaton",
    "region_margins",
    "region_of",
    "relative_dynamics",
    "relative_position",
    "sampled_path_leader",
    "straight_line_leader",
    "tracking_command",
]
