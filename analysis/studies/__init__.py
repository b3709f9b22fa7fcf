"""Basin studies: outcomes over many starts, parameters and noise seeds, chunked and resumable.

A study (:class:`StudyConfig`) is a basin model (:func:`basin_models`), a
sampling of starts (a grid with headings, or seeded random starts), sweeps
of parameters and noise levels, and noise seeds. :func:`run_study` runs its
chunks on local processes or a Dask cluster (:class:`LocalExecutor`,
:class:`DaskExecutor`) and stores each as a Parquet file as it finishes, so
a killed study resumes where it stopped with the same results.
:func:`outcome_fractions` and :func:`line_m_estimate` summarise the table;
:func:`plot_basin` and :func:`plot_fractions` draw it.
"""

from analysis.studies._chunks import RESULT_COLUMNS as RESULT_COLUMNS
from analysis.studies._chunks import run_chunk as run_chunk
from analysis.studies._clearance import clearance as clearance
from analysis.studies._config import SAMPLINGS as SAMPLINGS
from analysis.studies._config import SENSINGS as SENSINGS
from analysis.studies._config import StudyConfig as StudyConfig
from analysis.studies._executors import DaskExecutor as DaskExecutor
from analysis.studies._executors import LocalExecutor as LocalExecutor
from analysis.studies._executors import executor_for as executor_for
from analysis.studies._models import BasinModel as BasinModel
from analysis.studies._models import Obstacle as Obstacle
from analysis.studies._models import basin_models as basin_models
from analysis.studies._models import get_basin_model as get_basin_model
from analysis.studies._models import sensing_model as sensing_model
from analysis.studies._models import with_default_sensing as with_default_sensing
from analysis.studies._plots import OUTCOME_COLOURS as OUTCOME_COLOURS
from analysis.studies._plots import plot_basin as plot_basin
from analysis.studies._plots import plot_fractions as plot_fractions
from analysis.studies._scheduler import SchedulerError as SchedulerError
from analysis.studies._scheduler import SchedulerLost as SchedulerLost
from analysis.studies._store import StudyFolder as StudyFolder
from analysis.studies._study import check_study as check_study
from analysis.studies._study import run_study as run_study
from analysis.studies._summary import line_m_estimate as line_m_estimate
from analysis.studies._summary import outcome_fractions as outcome_fractions
from analysis.studies._summary import wilson_interval as wilson_interval

__all__ = [
    "OUTCOME_COLOURS",
    "RESULT_COLUMNS",
    "SAMPLINGS",
    "SENSINGS",
    "BasinModel",
    "DaskExecutor",
    "LocalExecutor",
    "Obstacle",
    "SchedulerError",
    "SchedulerLost",
    "StudyConfig",
    "StudyFolder",
    "basin_models",
    "check_study",
    "clearance",
    "executor_for",
    "get_basin_model",
    "line_m_estimate",
    "outcome_fractions",
    "plot_basin",
    "plot_fractions",
    "run_chunk",
    "run_study",
    "sensing_model",
    "wilson_interval",
    "with_default_sensing",
]
