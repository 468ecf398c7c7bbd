"""Node types written in Python: in graph files (visatec run, validate, nodes),
failures, threads and the garbage collector."""
import gc
import json
import os
import subprocess
import threading
import unittest
import weakref

from helpers import CLI, HERE, SOURCE, cli
import visatec
import nodes_for_tests as tn

GRAPH = os.path.join(HERE, "python_nodes_graph.yaml")
NODES = os.path.join(HERE, "nodes_for_tests.py")


def chain(*steps, **params):
    """numbers -> steps... -> collect, the steps given as (id, class or type)."""
    b = visatec.GraphBuilder()
    b.add_node("numbers", tn.Numbers, **params)
    previous = "numbers"
    for node_id, node_type in steps:
        b.add_node(node_id, node_type)
        b.connect(f"{previous}.value", f"{node_id}.value")
        previous = node_id
    b.add_node("collect", tn.Collect)
    b.connect(f"{previous}.value", "collect.value")
    return b.build()


class PythonNodesInGraphs(unittest.TestCase):
    def test_a_graph_file_names_its_python_nodes(self):
        graph = visatec.load(GRAPH)
        self.assertEqual([n["type"] for n in graph.nodes], ["test.Numbers", "test.AddOne", "test.Collect"])
        graph.run()
        self.assertEqual(tn.seen["collect"], [1.0, 2.0, 3.0, 4.0])

    def test_visatec_run_validate_and_nodes_see_them(self):
        code, out, err = cli("run", GRAPH)
        self.assertEqual(code, 0, err)
        code, out, _ = cli("validate", GRAPH)
        self.assertEqual(code, 0)
        self.assertIn("ok (3 nodes, 2 edges)", out)
        code, out, _ = cli("nodes", "test.Numbers", "--json", "--python", NODES)
        self.assertEqual(code, 0)
        contract = json.loads(out)[0]
        self.assertEqual(contract["doc"], "0, 1, 2, ... up to count.")
        self.assertEqual(contract["kind"], "source")
        self.assertEqual(contract["outputs"][0]["type"], "float")
        self.assertEqual(contract["params"][0]["name"], "count")
        self.assertEqual(contract["params"][0]["minimum"], 1)
        registry = visatec.Registry()
        registry.load_python(NODES)
        self.assertEqual(visatec.nodes("test.Numbers", registry=registry), json.loads(out))

    def test_only_graphs_with_python_files_load_the_interpreter(self):
        def loaded(graph):
            done = subprocess.run([CLI, "validate", graph], capture_output=True, text=True, timeout=60,
                                  env=dict(os.environ, LD_DEBUG="files"))
            self.assertEqual(done.returncode, 0, done.stderr[-2000:])
            return done.stderr
        without = loaded(os.path.join(SOURCE, "pipelines/servo_center.yaml"))
        self.assertNotIn("libpython", without)
        self.assertNotIn("visatec_python.so", without)
        self.assertIn("visatec_python.so", loaded(GRAPH))

    def first_diagnostic(self, broken_graph):
        with self.assertRaises(visatec.GraphError) as caught:
            visatec.load(os.path.join(SOURCE, "tests/graphs/broken", broken_graph))
        d = caught.exception.diagnostics[0]
        return d.line, d.column, d.message

    def test_python_node_parameters_are_checked_at_their_line(self):
        line, column, message = self.first_diagnostic("127_python_node_param_out_of_range.yaml")
        self.assertEqual((line, column), (8, 22))
        self.assertIn("outside its range [0, 10]", message)

    def test_a_broken_contract_is_a_located_error(self):
        line, column, message = self.first_diagnostic("123_python_unknown_port_type.yaml")
        self.assertEqual((line, column), (3, 10))
        self.assertIn("unknown_port_type.py:4: class Blur: input 'image': unknown value type 'imgae'", message)

        class NoProcess(visatec.Node):
            type = "test.NoProcess"
        with self.assertRaises(visatec.RegistryError) as caught:
            visatec.Registry().add(NoProcess)
        self.assertIn("class NoProcess: it defines no process", str(caught.exception))


class Failures(unittest.TestCase):
    def test_a_failing_python_node_stops_the_run_with_its_traceback(self):
        tn.closed.clear()
        graph = chain(("fail", tn.FailAt), count=100)
        with self.assertRaises(visatec.RunError) as caught:
            graph.run(threads=2)
        report = caught.exception.report
        self.assertFalse(report.ok)
        self.assertEqual((report.error_node, report.error_tick), ("fail", 2))
        text = str(caught.exception)
        self.assertIn("node 'fail' (test.FailAt) failed at tick 2", text)
        self.assertIn("Traceback (most recent call last)", text)
        self.assertIn("nodes_for_tests.py", text)
        self.assertIn("ValueError: refusing tick 2", text)
        self.assertEqual(tn.seen["collect"], [0.0, 1.0])  # the ticks before the failure
        self.assertIn("collect", tn.closed)  # close() ran on the other nodes
        self.assertLess(report.ticks, 100)
        # check=False returns the report instead.
        self.assertFalse(chain(("fail", tn.FailAt), count=5).run(check=False).ok)

    def test_the_cli_reports_a_python_failure_like_a_cpp_one(self):
        import tempfile
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", dir=HERE, delete=False) as f:
            f.write("python: [nodes_for_tests.py]\nnodes:\n"
                    "  numbers: {type: test.Numbers, params: {count: 10}}\n"
                    "  fail: {type: test.FailAt, params: {at: 1}, inputs: {value: numbers.value}}\n"
                    "  collect: {type: test.Collect, inputs: {value: fail.value}}\n")
        try:
            code, _, err = cli("run", f.name)
        finally:
            os.unlink(f.name)
        self.assertEqual(code, 1)
        self.assertIn("node 'fail' (test.FailAt) failed at tick 1", err)
        self.assertIn("ValueError: refusing tick 1", err)

    def test_a_value_of_the_wrong_type_names_the_output(self):
        class Wrong(visatec.Node):
            type = "test.Wrong"
            inputs = [visatec.Input("value", "float")]
            outputs = [visatec.Output("value", "float")]

            def process(self, context):
                return "not a number"
        with self.assertRaises(visatec.RunError) as caught:
            chain(("wrong", Wrong)).run()
        self.assertIn("output 'value'", str(caught.exception))


class ThreadsAndLifetimes(unittest.TestCase):
    def test_two_python_nodes_on_two_threads(self):
        b = visatec.GraphBuilder()
        b.add_node("numbers", tn.Numbers, count=40)
        for branch in ("left", "right"):
            b.add_node(branch, tn.SlowThread)
            b.connect("numbers.value", f"{branch}.value")
            b.add_node(f"{branch}_out", tn.Collect)
            b.connect(f"{branch}.value", f"{branch}_out.value")
        graph = b.build()
        done = []
        runner = threading.Thread(target=lambda: done.append(graph.run(threads=2, max_in_flight=4)))
        runner.start()
        runner.join(timeout=60)
        self.assertFalse(runner.is_alive(), "the run deadlocked")
        self.assertTrue(done[0].ok)
        for branch in ("left", "right"):
            self.assertEqual(sorted(tn.seen[f"{branch}_out"]), [float(i) for i in range(40)])
        self.assertGreaterEqual(len(tn.seen["left"] | tn.seen["right"]), 2)  # both threads ran Python

    def test_ctrl_c_stops_a_run_from_python(self):
        import signal
        import time
        graph = chain(("slow", tn.SlowThread), count=1000000)
        timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
        started = time.monotonic()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            graph.run(threads=2)
        self.assertLess(time.monotonic() - started, 10)
        self.assertGreater(len(tn.seen["collect"]), 0)
        self.assertIn("collect", tn.closed)

    def test_a_cycle_between_a_python_node_and_its_graph_is_freed(self):
        def make_cycle():
            class Holder(visatec.Node):
                type = "test.Holder"
                outputs = [visatec.Output("value", "float")]

                def process(self, context):
                    context.end_of_stream()
                    return 1.0
            b = visatec.GraphBuilder()
            b.add_node("holder", Holder)
            b.add_node("collect", tn.Collect)
            b.connect("holder.value", "collect.value")
            graph = b.build()
            graph.run()
            Holder.graph = graph  # graph -> its node class -> graph
            return weakref.ref(graph), weakref.ref(Holder)
        graph_ref, class_ref = make_cycle()
        gc.collect()
        self.assertIsNone(graph_ref())
        self.assertIsNone(class_ref())


if __name__ == "__main__":
    unittest.main()
