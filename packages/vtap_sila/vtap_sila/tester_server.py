"""The SiLA 2 server of the virtual tester: the TappedDensityTester feature (plus SiLAService, which sila2 adds).

    server = TesterServer(client_factory=ExperimentClient)   # a connected ExperimentClient per server
    server.start_insecure("127.0.0.1", 50052, enable_discovery=False)
"""
from __future__ import annotations

import uuid
from typing import Callable, Optional

from sila2.server import SilaServer

from vtap_sila.generated.tappeddensitytester import TappedDensityTesterFeature
from vtap_sila.tapped_density_tester import TappedDensityTester

SERVER_TYPE = "TappedDensityTester"
SERVER_VERSION = "0.1"
# fixed, so that an orchestrator that registered this tester finds it again after a restart
DEFAULT_SERVER_UUID = uuid.uuid5(uuid.NAMESPACE_URL, "vtap/sila/tapped-density-tester")


class TesterServer(SilaServer):
    def __init__(self, client_factory: Callable[[], object], server_name: str = "vtap tapped-density tester",
                 server_uuid: Optional[uuid.UUID] = None) -> None:
        super().__init__(server_name=server_name, server_type=SERVER_TYPE,
                         server_description="A virtual tapped-density tester (DEM simulation of the powder bed) "
                                            "driven through its ROS 2 interfaces",
                         server_version=SERVER_VERSION, server_vendor_url="https://example.org/vtap",
                         server_uuid=server_uuid or DEFAULT_SERVER_UUID)
        self.tester = TappedDensityTester(self, client_factory)
        self.set_feature_implementation(TappedDensityTesterFeature, self.tester)
