"""The one configuration layer: every TOML file rh2-sim reads or writes goes through here.

* :func:`load_toml` / :func:`loads_toml` read a file (UTF-8 and TOML checked, one-line
  errors) and apply the one schema rule (an optional top-level ``schema = 1``,
  :data:`SCHEMA`);
* :func:`from_dict` builds a (nested) frozen dataclass strictly: an unknown key is refused
  with a did-you-mean and the valid keys, a wrong type with a
  :class:`~rh2_sim.errors.ParameterError` naming ``section.key``;
* :func:`to_dict` and :func:`dump_toml` write one back (``tomli-w``), loading back to an
  equal object.
"""

from rh2_sim.config.tables import check_keys, check_value, from_dict, table_of, to_dict
from rh2_sim.config.toml_files import SCHEMA, check_schema, dump_toml, load_toml, loads_toml

__all__ = ["SCHEMA", "check_keys", "check_schema", "check_value", "dump_toml", "from_dict",
           "load_toml", "loads_toml", "table_of", "to_dict"]
