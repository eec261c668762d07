"""Turns Simulation's scenario argument into what the engine parses (YAML; JSON is YAML)."""
import json
import os


def _nest(flat):
    """{"camera.width": 80, "seed": 2} -> {"camera": {"width": 80}, "seed": 2}."""
    out = {}
    for key, value in flat.items():
        if not isinstance(key, str) or not key:
            raise ValueError(f"scenario: key {key!r} is not a non-empty string")
        if isinstance(value, dict):
            value = _nest(value)
        parts = key.split(".")
        node = out
        for i, part in enumerate(parts[:-1]):
            child = node.setdefault(part, {})
            if not isinstance(child, dict):
                raise ValueError(f"scenario: '{'.'.join(parts[:i + 1])}' is a value, "
                                 f"so '{key}' cannot set a key under it")
            node = child
        last = parts[-1]
        if isinstance(value, dict) and isinstance(node.get(last), dict):
            _merge(node[last], value, key)
        elif last in node:
            raise ValueError(f"scenario: '{key}' is given twice")
        else:
            node[last] = value
    return out


def _merge(into, extra, where):
    for k, v in extra.items():
        if isinstance(v, dict) and isinstance(into.get(k), dict):
            _merge(into[k], v, f"{where}.{k}")
        elif k in into:
            raise ValueError(f"scenario: '{where}.{k}' is given twice")
        else:
            into[k] = v


def scenario_text(scenario):
    """-> (kind, text) for the engine: ("default", ""), ("file", path) or ("text", yaml)."""
    if scenario is None:
        return "default", ""
    if isinstance(scenario, dict):
        try:
            return "text", json.dumps(_nest(scenario), allow_nan=False)
        except TypeError as e:
            raise ValueError(f"scenario: {e}") from None
        except ValueError as e:
            if str(e).startswith("scenario:"):
                raise
            raise ValueError(f"scenario: {e} (NaN or infinity)") from None
    if isinstance(scenario, os.PathLike):
        return "file", os.fspath(scenario)
    if isinstance(scenario, str):
        if "\n" in scenario or ":" in scenario and not os.path.exists(scenario):
            return "text", scenario
        return "file", scenario
    raise TypeError("scenario: expected None, a path, YAML text or a dict, got "
                    f"{type(scenario).__name__}")
