"""A Dask LocalCluster gives the table of local processes."""

import pandas as pd
import pytest

from analysis.studies import DaskExecutor, LocalExecutor, StudyConfig, run_study


def test_a_local_cluster_gives_the_table_of_local_processes(tmp_path):
    pytest.importorskip("distributed", reason='needs pip install "hybridkit[dask]"')
    config = StudyConfig("fig3-8", region=(-2.0, 2.0, -2.0, 2.0), grid=(3, 3), noise=(0.0, 0.01),
                         t_final=20.0, chunk_size=4)  # fmt: skip
    local = run_study(config, tmp_path / "local", executor=LocalExecutor(2))
    cluster = run_study(config, tmp_path / "dask", executor=DaskExecutor("local", 2))
    pd.testing.assert_frame_equal(local, cluster)
    assert len(local) == 18


def test_a_bad_scheduler_address_is_refused():
    pytest.importorskip("distributed", reason='needs pip install "hybridkit[dask]"')
    with pytest.raises(ValueError, match="--scheduler must be tcp://HOST:PORT or local"):
        DaskExecutor("http://example:80")


def test_without_dask_the_error_names_the_extra(monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "distributed", None)  # import fails
    with pytest.raises(ValueError, match=r'needs Dask.*pip install "hybridkit\[dask\]"'):
        DaskExecutor("local")


def test_a_scheduler_address_runs_the_study_on_that_cluster(tmp_path):
    distributed = pytest.importorskip("distributed", reason='needs pip install "hybridkit[dask]"')
    config = StudyConfig("fig3-8", region=(-1.0, 1.0, -1.0, 1.0), grid=(2, 2), t_final=5.0,
                         chunk_size=2)  # fmt: skip
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tcp://",
        dashboard_address=None,
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://")
        remote = run_study(config, tmp_path / "remote", executor=DaskExecutor(address))
    local = run_study(config, tmp_path / "local")
    pd.testing.assert_frame_equal(local, remote)
