"""Checks of Drake's own config structs in a scenario (`plant:`, `simulator:`), made
when the scenario loads: Drake would read any text into them and refuse it only when
the simulation is built, after `plan` had accepted it."""

import math

from pydrake.systems.analysis import GetIntegrationSchemes

from drake_walk.common.errors import InputError

# MultibodyPlantConfig's text fields and what Drake 1.x accepts in them.
CONTACT_MODELS = ("point", "hydroelastic", "hydroelastic_with_fallback")
DISCRETE_CONTACT_APPROXIMATIONS = ("sap", "similar", "lagged", "tamsi", "")
CONTACT_SURFACE_REPRESENTATIONS = ("polygon", "triangle")
# A paced run (target_realtime_rate > 0) below this rate would take many times its
# simulated time on the wall clock.
MIN_TARGET_REALTIME_RATE = 0.1


def _one_of(name: str, value: str, valid) -> None:
    if value not in valid:
        raise InputError(f"{name} = {value!r}: must be one of "
                         f"{', '.join(repr(v) for v in valid)}")


def _positive(name: str, value: float, unit: str) -> None:
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{name} = {value!r}: must be a finite number > 0 {unit}")


def check_plant_config(config) -> None:
    """InputError naming the first `plant.*` field Drake would refuse (or misuse)."""
    _one_of("plant.contact_model", config.contact_model, CONTACT_MODELS)
    _one_of("plant.discrete_contact_approximation",
            config.discrete_contact_approximation, DISCRETE_CONTACT_APPROXIMATIONS)
    _one_of("plant.contact_surface_representation",
            config.contact_surface_representation, CONTACT_SURFACE_REPRESENTATIONS)
    _positive("plant.penetration_allowance", config.penetration_allowance, "m")
    _positive("plant.stiction_tolerance", config.stiction_tolerance, "m/s")
    if not (math.isfinite(config.sap_near_rigid_threshold)
            and config.sap_near_rigid_threshold >= 0):
        raise InputError(f"plant.sap_near_rigid_threshold = "
                         f"{config.sap_near_rigid_threshold!r}: must be a finite number "
                         f">= 0")
    if not math.isfinite(config.time_step):
        raise InputError(f"plant.time_step = {config.time_step!r}: must be a finite "
                         f"number > 0 s")


def check_simulator_config(config) -> None:
    """InputError naming the first `simulator.*` field Drake would refuse, or that
    would make a run mean something else (a start time other than 0: the plans start
    at t = 0) or crawl (a paced run far below real time)."""
    _one_of("simulator.integration_scheme", config.integration_scheme,
            GetIntegrationSchemes())
    _positive("simulator.max_step_size", config.max_step_size, "s")
    _positive("simulator.accuracy", config.accuracy, "")
    if config.start_time != 0:
        raise InputError(f"simulator.start_time = {config.start_time!r}: must be 0 "
                         f"(every plan and dance starts at t = 0)")
    rate = config.target_realtime_rate
    if not (math.isfinite(rate) and (rate == 0 or rate >= MIN_TARGET_REALTIME_RATE)):
        raise InputError(
            f"simulator.target_realtime_rate = {rate!r}: must be 0 (as fast as "
            f"possible) or a pace >= {MIN_TARGET_REALTIME_RATE} times real time")
