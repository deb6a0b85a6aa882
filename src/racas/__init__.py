"""racas: control any robot through the API it already exposes, with three model roles."""

from racas.errors import AdapterError, ConfigError, ModelReplyError, RacasError, SafetyStop

__version__ = "0.1.0"

__all__ = ["AdapterError", "ConfigError", "ModelReplyError", "RacasError", "SafetyStop"]
