"""What a claim reads: a reference ``PRESET:PATH`` to one value of a preset's document.

A claim never computes a metric; it names one. The document is the preset's
``metrics.json`` (a ``hybridkit run`` scenario) or ``gains.json`` (a gain
table of Appendix C, the document ``hybridkit gains --json`` prints, with its
verdict). ``PATH`` walks it with ``/`` between keys (condition ids such as
``C-1.2a`` hold dots) and integers indexing lists:
``figC-3:runs/0/followers/1/ise``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["MissingMetric", "Reference", "parse_reference"]


class MissingMetric(LookupError):
    """A path names a key or index that the document does not have."""


@dataclass(frozen=True)
class Reference:
    """One value of one preset's document.

    Parameters
    ----------
    preset : str
        The preset (or gain table) whose document holds the value.
    path : tuple of str
        Keys and list indices (as text) from the document's root.

    Examples
    --------
    >>> ref = parse_reference("figB-3:summary/n_failed")
    >>> ref.preset, ref.path
    ('figB-3', ('summary', 'n_failed'))
    >>> ref.read({"summary": {"n_failed": 4}})
    4
    >>> str(ref)
    'figB-3:summary/n_failed'
    """

    preset: str
    path: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.preset}:{'/'.join(self.path)}"

    def read(self, document: Mapping[str, Any]) -> Any:
        """The value the path names in ``document``.

        Raises
        ------
        MissingMetric
            Naming the first key or index the document does not have.
        """
        value: Any = document
        for depth, key in enumerate(self.path):
            where = "/".join(self.path[: depth + 1])
            if isinstance(value, Mapping):
                if key not in value:
                    raise MissingMetric(f"{self.preset}'s document has no {where}")
                value = value[key]
            elif isinstance(value, list) and key.isdigit():
                if int(key) >= len(value):
                    raise MissingMetric(
                        f"{self.preset}'s document has {len(value)} items at "
                        f"{'/'.join(self.path[:depth]) or 'its root'}, not {where}"
                    )
                value = value[int(key)]
            else:
                raise MissingMetric(f"{self.preset}'s document has no {where}")
        return value


def parse_reference(text: Any) -> Reference:
    """Read ``PRESET:PATH``.

    Parameters
    ----------
    text : str
        The reference, e.g. ``"figA-2:summary/time_to_source"``.

    Returns
    -------
    Reference

    Raises
    ------
    ValueError
        If ``text`` is not a string of the form ``PRESET:KEY/KEY...`` with
        non-empty parts.

    Examples
    --------
    >>> parse_reference("figA-2")
    Traceback (most recent call last):
    ...
    ValueError: must be PRESET:PATH (e.g. 'figB-3:summary/n_failed'), got 'figA-2'
    """
    example = "e.g. 'figB-3:summary/n_failed'"
    if not isinstance(text, str):
        raise ValueError(f"must be a string PRESET:PATH ({example}), got {text!r}")
    preset, colon, path = text.partition(":")
    keys = tuple(path.split("/"))
    if not colon or not preset.strip() or not all(k.strip() for k in keys):
        raise ValueError(f"must be PRESET:PATH ({example}), got {text!r}")
    return Reference(preset.strip(), tuple(k.strip() for k in keys))
