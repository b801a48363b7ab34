"""Schemathesis over the API's own OpenAPI document: every route, a bounded number of generated
requests each (valid and invalid), with its checks on — no server error, status codes, content
types, headers and bodies as the document says.

One check is left out: "positive data acceptance". A request the schema accepts may still
describe no mission (``{"text": "*"}``); the contract asks for a 422 that names the problem,
which that check would count as a rejection of valid input."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings

from services.ui.app import UISettings
from tests.test_ui_api import running_ui

schemathesis = pytest.importorskip("schemathesis", reason="schemathesis is not installed (make test installs it)")
from schemathesis.checks import positive_data_acceptance  # noqa: E402

# the Host check of the loopback profile refuses the test client's default "testserver"
HOST = {"host": "127.0.0.1:8000"}


@pytest.fixture(scope="module")
def api():
    with running_ui(UISettings(vessel="v", plan_timeout_s=2, translate_timeout_s=2)) as (client, _token, _hub):
        yield schemathesis.openapi.from_asgi("/openapi.json", client.app, headers=HOST)


def test_every_route_answers_as_its_document_says(api):
    operations = [result.ok() for result in api.get_all_operations()]
    assert len(operations) >= 10  # the document lists the routes: an empty one would pass vacuously
    for op in operations:
        @settings(max_examples=12, deadline=None, database=None, suppress_health_check=list(HealthCheck))
        @given(case=op.as_strategy())
        def check(case):
            case.call_and_validate(headers=HOST, excluded_checks=[positive_data_acceptance])

        check()
