"""patchseg.train on a one-mesh cache, with its progress callback."""

import json

import pytest

import patchseg
from conftest import run_cli


@pytest.fixture(scope="module")
def cache(cli, tmp_path_factory):
    root = tmp_path_factory.mktemp("train")
    (root / "data" / "train").mkdir(parents=True)
    mesh = root / "data" / "train" / "pose1.obj"
    run_cli(cli, "mannequin", "-o", mesh, "--labels", mesh.with_suffix(".txt"), "--cell-size", 0.1)
    run_cli(cli, "preprocess", "--dataset", root / "data", "--out", root / "cache", "--m", 50)
    return root / "cache"


def test_train_reports_progress_and_writes_the_run(cache, tmp_path):
    reports, messages = [], []
    result = patchseg.train(cache, tmp_path / "run", epochs=2, width=0.125, samples_per_class=16, batch=16,
                            validation_fraction=0, progress_every=1, progress=reports.append,
                            on_message=messages.append)
    assert result.epochs == 2 and not result.validated and result.best_epoch == 1
    assert (tmp_path / "run" / "model.psm").is_file() and result.model_path.endswith("model.psm")
    assert reports and all(isinstance(r, patchseg.TrainingProgress) for r in reports)
    assert {r.epoch for r in reports} == {0, 1} and all(r.epochs == 2 for r in reports)
    assert reports[-1].batch == reports[-1].batches
    assert messages
    # The model it wrote segments.
    labels = patchseg.segment(cache.parent / "data" / "train" / "pose1.obj", model=[result.model_path]).vertex_labels
    assert labels.min() >= 1 and labels.max() <= 8


def test_a_folder_with_a_run_is_refused(cache, tmp_path):
    options = dict(epochs=1, width=0.125, samples_per_class=8, validation_fraction=0, progress=lambda report: None)
    patchseg.train(cache, tmp_path / "run", **options)
    with pytest.raises(patchseg.InputError, match="run"):
        patchseg.train(cache, tmp_path / "run", **options)


def test_a_callback_error_stops_the_run(cache, tmp_path):
    def fail(report):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        patchseg.train(cache, tmp_path / "run", epochs=1, width=0.125, samples_per_class=8, validation_fraction=0,
                       progress_every=1, progress=fail)


def test_train_a_residual_network(cache, tmp_path):
    result = patchseg.train(cache, tmp_path / "run", epochs=1, width=0.125, samples_per_class=8, batch=16,
                            validation_fraction=0, arch="resnet50", progress=lambda report: None)
    run = json.loads((tmp_path / "run" / "run.json").read_text())
    assert run["options"]["arch"] == "resnet50" and run["model"].startswith("resnet50")
    labels = patchseg.segment(cache.parent / "data" / "train" / "pose1.obj", model=[result.model_path]).vertex_labels
    assert labels.min() >= 1 and labels.max() <= 8


def test_an_unknown_architecture_is_refused(cache, tmp_path):
    with pytest.raises(patchseg.UsageError, match="resnet"):
        patchseg.train(cache, tmp_path / "run", epochs=1, width=0.125, samples_per_class=8, validation_fraction=0,
                       arch="alexnet", progress=lambda report: None)
