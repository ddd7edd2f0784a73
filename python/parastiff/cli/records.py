"""How the commands name the robot in their outputs: titles and PNG metadata of its record.

The record is :func:`parastiff.model_source.load_robot`'s (name, source, parameters).
"""

from __future__ import annotations

from typing import Any

from ..strict_json import dumps

__all__ = ["png_metadata", "robot_title"]


def robot_title(record: dict[str, Any]) -> str:
    """``"NAME [preset or path or source]"``: the robot in a title or a report line."""
    where = record.get("preset") or record.get("path") or record["source"]
    return f"{record.get('name')} [{where}]"


def png_metadata(record: dict[str, Any]) -> dict[str, str]:
    """The PNG metadata of a figure of the robot: its record as JSON in ``Description``."""
    return {"Description": dumps({"model": record}, sort_keys=True)}
