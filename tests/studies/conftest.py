"""Shared fixture of the study tests: one 2-worker LocalCluster for the whole session."""

import pytest


@pytest.fixture(scope="session")
def client():
    """A ``dask.distributed`` client to a 2-worker, single-threaded LocalCluster."""
    pytest.importorskip("distributed")
    from propnoise.studies.runner import make_client

    client, cluster = make_client(workers=2)
    yield client
    client.close()
    cluster.close()
