"""Which presets exist and what their documents hold, so that a ledger is checked before any run.

Every name a claim may read is one of :data:`KINDS`' presets: a ``hybridkit
run`` scenario (its ``metrics.json``) or a gain table of Appendix C (its
``gains.json``). The shape of each family's document is written here as a
template; ``tests/analysis/claims`` hold it against the documents the presets
really write, so a renamed key fails a test rather than a claim.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from analysis.claims._documents import Reference

__all__ = ["KINDS", "TEMPLATES", "check_reference", "document_name", "family_of"]

#: A template's wildcard: any key (or list index) here, and anything below it.
ANY = "**"
#: A template's list item: any index.
ITEM = "*"

_SEEKING_RUN = (
    "seed run initial_pose outcome time_to_source path_length convergence "
    "final_distance total_path_length"
)
_AVOIDANCE_RUN = (
    "seed run initial_pose outcome time_to_source path_length convergence final_distance "
    "total_path_length min_clearance safety_clearance entered_safety_region crash_time "
    "mode_switches time_in_mode"
)
_AVOIDANCE_SUMMARY = (
    "n_runs n_reached n_timeout n_stuck n_crashed n_entered_safety_region failure n_failed "
    "min_clearance mean_mode_switches max_mode_switches time_to_source"
)
_FOLLOWER = (
    "follower outcome ise min_obstacle_clearance leader_lost_events leader_lost_time "
    "leader_mistaken_events leader_mistaken_time"
)
_FORMATION_RUN = (
    "seed run initial_pose outcome time_to_source robot_outcomes "
    "leader_min_obstacle_clearance min_inter_robot_distance collisions end_time"
)
_GAIN_CONDITION = "lhs rhs margin holds relation formula description"
_CONDITION_IDS = "C-1.1 C-1.2a C-1.2b C-1.2c C-1.2d C-1.2e C-1.2f C-2.1"


def _leaves(words: str) -> dict[str, Any]:
    return dict.fromkeys(words.split())


def _gain_verdict() -> dict[str, Any]:
    """The gain checker's verdict, as a formation preset's summary and a gain table hold it."""
    return {
        **_leaves("reading all_hold failing degenerate v_L"),
        "conditions": {c: {**_leaves(_GAIN_CONDITION), ANY: None} for c in _CONDITION_IDS.split()},
    }


#: The shape of each family's document: keys, ``*`` for any list index, ``**`` for anything.
TEMPLATES: Mapping[str, Mapping[str, Any]] = MappingProxyType(
    {
        "seeking": {
            "summary": _leaves(
                "time_to_source path_length path_consistency convergence final_distance n_reached"
            ),
            "thesis": _leaves("time_to_source path_length path_consistency convergence"),
            "runs": {ITEM: _leaves(_SEEKING_RUN)},
            "parameters": {ANY: None},
        },
        "avoidance": {
            "summary": _leaves(_AVOIDANCE_SUMMARY),
            "thesis": _leaves("runs failed failure statement"),
            "runs": {ITEM: _leaves(_AVOIDANCE_RUN)},
            "parameters": {ANY: None},
        },
        "formation": {
            "summary": {
                **_leaves("n_runs n_reached n_collision_free min_inter_robot_distance max_ise"),
                "gain_conditions": _gain_verdict(),
            },
            "runs": {
                ITEM: {
                    **_leaves(_FORMATION_RUN),
                    "followers": {ITEM: {**_leaves(_FOLLOWER), "region_time": {ANY: None}}},
                }
            },
            "parameters": {ANY: None},
        },
        "gains": {"preset": None, **_gain_verdict()},
        "bouncing-ball": {
            "summary": _leaves("n_jumps max_jump_time_error zeno_time"),
            "runs": {ITEM: _leaves("seed outcome jump_times max_jump_time_error")},
            "parameters": {ANY: None},
        },
    }
)


def _families() -> dict[str, str]:
    from analysis.formation import formation_presets
    from analysis.gains import list_presets as gain_tables
    from models.avoidance import list_avoidance_presets
    from models.presets import list_presets

    families = {name: "seeking" for name in list_presets()}
    families.update({name: "avoidance" for name in list_avoidance_presets()})
    families.update({name: "formation" for name in formation_presets()})
    families.update({name: "gains" for name in gain_tables()})
    families["bouncing-ball"] = "bouncing-ball"
    return families


#: Every preset a claim may name, with its family (a key of :data:`TEMPLATES`).
KINDS: Mapping[str, str] = MappingProxyType(_families())


def family_of(preset: str) -> str:
    """The family of ``preset`` (``"seeking"``, ``"avoidance"``, ``"formation"``, ``"gains"``...).

    Raises
    ------
    KeyError
        If no preset has that name.

    Examples
    --------
    >>> family_of("figB-3"), family_of("tableC-1")
    ('avoidance', 'gains')
    """
    return KINDS[preset]


def document_name(preset: str) -> str:
    """The file in a preset's folder that claims read: ``gains.json`` or ``metrics.json``.

    Examples
    --------
    >>> document_name("table5-1"), document_name("fig6-1")
    ('gains.json', 'metrics.json')
    """
    return "gains.json" if family_of(preset) == "gains" else "metrics.json"


def check_reference(reference: Reference) -> None:
    """Refuse a reference to a preset that does not exist or a key its document does not have.

    Parameters
    ----------
    reference : Reference
        What a claim reads.

    Raises
    ------
    ValueError
        Naming the unknown preset (with the closest names) or the first key
        of the path that the family's document does not have (with the keys
        it has there).

    Examples
    --------
    >>> from analysis.claims._documents import parse_reference
    >>> check_reference(parse_reference("figB-3:summary/n_trapped"))
    Traceback (most recent call last):
    ...
    ValueError: figB-3's metrics.json has no summary/n_trapped; summary has ...
    """
    from hybrid.validate import did_you_mean

    if reference.preset not in KINDS:
        raise ValueError(
            f"no preset is named {reference.preset!r}"
            f"{did_you_mean(reference.preset, KINDS)}; the presets are `hybridkit list`'s "
            "scenarios and the gain tables "
            + ", ".join(n for n, f in KINDS.items() if f == "gains")
        )
    node: Any = TEMPLATES[family_of(reference.preset)]
    name = f"{reference.preset}'s {document_name(reference.preset)}"
    for depth, key in enumerate(reference.path):
        asked, here = "/".join(reference.path[: depth + 1]), "/".join(reference.path[:depth])
        if node is None:
            raise ValueError(f"{name} has no {asked}: {here} is a value, not a table")
        if key in node:
            node = node[key]
        elif ITEM in node and key.isdigit():
            node = node[ITEM]
        elif ANY in node:
            return
        else:
            has = sorted(k for k in node if k not in (ANY, ITEM))
            listed = ", ".join(has) if has else "a list (index it with 0, 1, ...)"
            raise ValueError(f"{name} has no {asked}; {here or 'the document'} has {listed}")
