"""The visatec module from Python: load, validate, run and inspect graphs,
C++ nodes driven from Python, images shared without copies."""
import gc
import json
import os
import tempfile
import unittest

import numpy as np

from helpers import CLI, HERE, SOURCE, cli
import visatec
import nodes_for_tests as tn


class LoadValidateRun(unittest.TestCase):
    def test_load_and_inspect_a_pipeline(self):
        graph = visatec.load(os.path.join(SOURCE, "pipelines/example_edges.yaml"), set=["sigma=3.5"])
        self.assertEqual(graph.name, "edges")
        ids = [n["id"] for n in graph.nodes]
        self.assertEqual(ids, ["read", "blur", "sobel", "magnitude", "bright", "mask", "write"])
        blur = next(n for n in graph.nodes if n["id"] == "blur")
        self.assertEqual(blur["type"], "image.GaussianBlur")
        self.assertEqual(blur["params"]["sigma"], 3.5)
        self.assertIn({"from": "read.image", "to": "blur.image", "feedback": False}, graph.edges)

    def test_errors_carry_every_diagnostic_as_the_cli_prints_them(self):
        broken = os.path.join(SOURCE, "tests/graphs/broken/12_param_wrong_type.yaml")
        with self.assertRaises(visatec.GraphError) as caught:
            visatec.load(broken)
        diagnostics = caught.exception.diagnostics
        self.assertEqual(len(diagnostics), 2)
        first = diagnostics[0]
        self.assertEqual((first.file, first.line, first.column), (broken, 8, 14))
        self.assertIn("parameter 'sigma' expects float, got 'wide'", first.message)
        code, _, err = cli("validate", broken)
        self.assertEqual(code, 2)
        for d in diagnostics:
            self.assertIn(str(d), err)
        self.assertEqual(str(caught.exception).strip(), "\n".join(str(d) for d in diagnostics))
        self.assertEqual([str(d) for d in visatec.validate(broken)], [str(d) for d in diagnostics])
        self.assertEqual(visatec.validate(os.path.join(SOURCE, "pipelines/example_edges.yaml")), [])

    def test_node_contracts_are_those_of_visatec_nodes_json(self):
        code, out, _ = cli("nodes", "--json")
        self.assertEqual(code, 0)
        self.assertEqual(visatec.nodes(), json.loads(out))
        blur = visatec.nodes("image.GaussianBlur")[0]
        self.assertEqual([p["name"] for p in blur["inputs"]], ["image"])
        with self.assertRaises(KeyError):
            visatec.nodes("image.GausianBlur")

    def test_run_with_a_trace_and_read_it(self):
        with tempfile.TemporaryDirectory() as out:
            graph = visatec.load(os.path.join(SOURCE, "pipelines/example_edges.yaml"), set=[f"output={out}"])
            trace = os.path.join(out, "trace.json")
            report = graph.run(threads=2, trace=trace)
            self.assertTrue(report.ok)
            self.assertEqual(report.ticks, 3)
            self.assertEqual(len([f for f in os.listdir(out) if f.endswith(".png")]), 3)
            read = visatec.read_trace(trace)
            self.assertEqual(read.graph_name, "edges")
            self.assertEqual(len([e for e in read.events if e.name == "blur"]), 3)
            summary = read.summary()
            self.assertEqual({t.node for t in summary.nodes}, set(read.nodes))
            self.assertEqual(next(t for t in summary.nodes if t.node == "sobel").calls, 3)
            self.assertIn("critical path", str(summary))
            code, text, _ = cli("trace", "summary", trace)
            self.assertEqual(code, 0)
            self.assertEqual(text, str(summary))


class BuilderAndImages(unittest.TestCase):
    def test_a_cpp_node_driven_by_python_nodes(self):
        b = visatec.GraphBuilder()
        b.add_node("images", tn.Images, count=3)
        b.add_node("blur", "image.GaussianBlur", sigma=1.0)
        b.add_node("out", tn.CollectImages)
        b.connect("images.image", "blur.image").connect("blur.image", "out.image")
        graph = b.build()
        graph.run(threads=2)
        got = tn.seen["out"]
        self.assertEqual(len(got), 3)
        for tick, image in enumerate(got):
            self.assertEqual(image.shape, (60, 80))
            self.assertEqual(image.dtype, np.uint8)
            self.assertTrue((image == tick).all())  # a flat image stays flat under a blur

    def test_builder_problems_are_graph_errors(self):
        b = visatec.GraphBuilder()
        b.add_node("blur", "image.GaussianBlur", sigma=-1.0)
        with self.assertRaises(visatec.GraphError) as caught:
            b.build()
        messages = [d.message for d in caught.exception.diagnostics]
        self.assertTrue(any("sigma" in m for m in messages), messages)
        self.assertTrue(any("image" in m for m in messages), messages)  # its input is unconnected

    def test_images_cross_without_copies_and_outlive_the_graph(self):
        tn.sent_arrays.clear()
        b = visatec.GraphBuilder()
        b.add_node("images", tn.Images, count=3)
        b.add_node("out", tn.CollectImages)
        b.connect("images.image", "out.image")
        b.build().run()
        got = tn.seen["out"]
        self.assertEqual(len(got), 3)
        for sent, received in zip(tn.sent_arrays, got):
            # numpy -> cv::Mat -> numpy: the same buffer all the way.
            self.assertEqual(received.__array_interface__["data"][0], sent.__array_interface__["data"][0])
            self.assertFalse(received.flags.writeable)  # values are shared: read-only
        # The Mats hold the arrays: the sender's arrays dropped, graph gone, the pixels stay.
        expected = [int(a[0, 0]) for a in tn.sent_arrays]
        tn.sent_arrays.clear()
        gc.collect()
        self.assertEqual([int(a[0, 0]) for a in got], expected)
        self.assertEqual([int(a.sum()) for a in got], [v * 60 * 80 for v in expected])

    def test_cpp_images_become_arrays_that_keep_the_mat(self):
        b = visatec.GraphBuilder()
        b.add_node("read", "image.Read", path=os.path.join(SOURCE, "pipelines/images/pic5.png"))
        b.add_node("out", tn.CollectImages)
        b.connect("read.image", "out.image")
        b.build().run()
        image = tn.seen["out"][0]
        gc.collect()
        self.assertEqual(image.ndim, 3)
        self.assertEqual(image.shape[2], 3)
        self.assertEqual(image.dtype, np.uint8)
        self.assertGreater(int(image.max()), 0)

    def test_formats_cross_as_documented(self):
        class Formats(visatec.Node):
            type = "test.Formats"
            outputs = [visatec.Output("pose", "pose"), visatec.Output("camera", "camera"),
                       visatec.Output("keypoints", "keypoints"), visatec.Output("hypotheses", "object_hypotheses")]

            def process(self, context):
                context.end_of_stream()
                context.send("pose", [0.1, 0.2, 0.3, 0.0, 0.0, 1.5])
                camera = visatec.CameraModel.from_fov(80, 60, 1.0)
                camera.wMc = np.array([0, 0, 0.5, 3.14, 0, 0])
                context.send("camera", camera)
                k = visatec.Keypoint()
                k.position, k.response, k.attributes = (3.5, 4.0), 0.25, [("scale", 2.0)]
                context.send("keypoints", [k])
                h = visatec.ObjectHypothesis()
                h.object, h.algorithm, h.cMo, h.confidence = "socket", "tensor", [0, 0, 0.4, 0, 0, 0.1], 0.9
                context.send("hypotheses", [h])

        b = visatec.GraphBuilder()
        b.add_node("formats", Formats)
        for port in ("pose", "camera", "keypoints", "hypotheses"):
            b.add_node(port, tn.Collect)
            b.connect(f"formats.{port}", f"{port}.value")
        b.build().run()
        pose = tn.seen["pose"][0]
        self.assertEqual((pose.shape, pose.dtype), ((6,), np.float64))
        np.testing.assert_allclose(pose, [0.1, 0.2, 0.3, 0.0, 0.0, 1.5])
        camera = tn.seen["camera"][0]
        self.assertEqual((camera.width, camera.height), (80, 60))
        np.testing.assert_allclose(camera.wMc, [0, 0, 0.5, 3.14, 0, 0])
        keypoint = tn.seen["keypoints"][0][0]
        self.assertEqual((keypoint.position, keypoint.response, keypoint.attributes), ((3.5, 4.0), 0.25, [("scale", 2.0)]))
        hypothesis = tn.seen["hypotheses"][0][0]
        self.assertEqual((hypothesis.object, hypothesis.algorithm, hypothesis.confidence), ("socket", "tensor", 0.9))
        np.testing.assert_allclose(hypothesis.cMo, [0, 0, 0.4, 0, 0, 0.1])

    def test_value_objects(self):
        camera = visatec.CameraModel.from_fov(80, 60, 1.0)
        self.assertEqual((camera.width, camera.height), (80, 60))
        self.assertAlmostEqual(camera.cx, 39.5)
        self.assertEqual(camera.camera_matrix.shape, (3, 3))
        self.assertIsNone(camera.wMc)
        camera.wMc = [0, 0, 1, 0, 0, 0]
        self.assertEqual(list(camera.wMc), [0, 0, 1, 0, 0, 0])
        h = visatec.ObjectHypothesis()
        h.cMo = np.array([0.1, 0, 0.5, 0, 0, 0.2])
        self.assertAlmostEqual(h.cMo[5], 0.2)


if __name__ == "__main__":
    unittest.main()
