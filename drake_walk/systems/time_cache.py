"""A cache entry of a time-driven system: one evaluation per context time."""

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer


def time_cache(system: LeafSystem, evaluate):
    """A cache entry of `system` holding evaluate(t) at the context's time."""
    def calc(context, value, system=system):  # `system` names the owner in profiles
        value.set_value(evaluate(context.get_time()))

    return system.DeclareCacheEntry(
        description="sample at the current time",
        value_producer=ValueProducer(
            allocate=lambda: AbstractValue.Make(object()), calc=calc),
        prerequisites_of_calc={system.time_ticket()})
