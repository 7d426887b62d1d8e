"""The numeric core: numbers only, numpy only (SPEC §7, DESIGN.md).

Every module here works on arrays of shape (N, ...) and imports nothing from
``quatcli.io`` or ``quatcli.cli``: the arrows point down only. The public
API (``import quatcli``) re-exports from these modules.
"""
