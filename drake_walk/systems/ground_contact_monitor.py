"""The GroundContactMonitor system: contacts of anything but the soles (a fall)."""

from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem


class GroundContactMonitor(LeafSystem):
    """Counts ground contacts of anything but the soles (a fall shows up here).

    .. pydrake_system::

        name: GroundContactMonitor
        input_ports:
        - contact_results      # the plant's ContactResults
        output_ports:
        - non_sole_contacts    # number of contact points on bodies other than the feet
    """

    def __init__(self, plant, model_instance, sole_body_names):
        """Contacts of the bodies of `model_instance` other than `sole_body_names` (the
        feet) count."""
        super().__init__()
        feet = {plant.GetBodyByName(name, model_instance).index()
                for name in sole_body_names}
        # As ints: a BodyIndex hashes and compares through pybind11.
        self._robot_bodies = {int(index) for index in plant.GetBodyIndices(model_instance)
                              if index not in feet}
        self._contact_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort("non_sole_contacts", 1, self._calc_count)

    def _calc_count(self, context, output):
        results = self._contact_port.Eval(context)
        robot_bodies = self._robot_bodies
        count = 0
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)  # fetched once per contact
            if (int(info.bodyA_index()) in robot_bodies
                    or int(info.bodyB_index()) in robot_bodies):
                count += 1
        output.SetFromVector([float(count)])
