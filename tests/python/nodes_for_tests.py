"""Python node types the Python tests use (named by tests/python/*.yaml too)."""
import threading
import time

import numpy as np
import visatec

# What the nodes saw, by node id: the tests read it after a run.
seen = {}
closed = []
sent_arrays = []


class Numbers(visatec.Node):
    """0, 1, 2, ... up to count."""
    type = "test.Numbers"
    outputs = [visatec.Output("value", "float", "the tick as a float")]
    params = [visatec.Param("count", 5, "how many", minimum=1)]

    def open(self, context):
        self.count = context.params["count"]

    def process(self, context):
        if context.tick + 1 >= self.count:
            context.end_of_stream()
        return float(context.tick)


class AddOne(visatec.Node):
    type = "test.AddOne"
    inputs = [visatec.Input("value", "float")]
    outputs = [visatec.Output("value", "float", "value + 1")]

    def process(self, context):
        return context["value"] + 1.0


class Collect(visatec.Node):
    """Keeps every value it gets in seen[node id]."""
    type = "test.Collect"
    inputs = [visatec.Input("value", "any")]

    def open(self, context):
        self.id = context.node_id
        seen[self.id] = []

    def process(self, context):
        seen[self.id].append(context["value"])

    def close(self):
        closed.append(self.id)


class Images(visatec.Node):
    """Sends fresh 60x80 uint8 images, remembering each in sent_arrays."""
    type = "test.Images"
    outputs = [visatec.Output("image", "image")]
    params = [visatec.Param("count", 3, "how many", minimum=1)]

    def open(self, context):
        self.count = context.params["count"]

    def process(self, context):
        image = np.full((60, 80), context.tick, dtype=np.uint8)
        sent_arrays.append(image)
        if context.tick + 1 >= self.count:
            context.end_of_stream()
        return image


class CollectImages(visatec.Node):
    type = "test.CollectImages"
    inputs = [visatec.Input("image", "image")]

    def open(self, context):
        self.id = context.node_id
        seen[self.id] = []

    def process(self, context):
        seen[self.id].append(context["image"])


class FailAt(visatec.Node):
    """Raises ValueError at tick `at`."""
    type = "test.FailAt"
    inputs = [visatec.Input("value", "float")]
    outputs = [visatec.Output("value", "float")]
    params = [visatec.Param("at", 2, "the failing tick")]

    def open(self, context):
        self.at = context.params["at"]

    def process(self, context):
        if context.tick == self.at:
            raise ValueError(f"refusing tick {context.tick}")
        return context["value"]


class SlowThread(visatec.Node):
    """Sleeps (the GIL is free meanwhile), records its thread, passes the value on."""
    type = "test.SlowThread"
    inputs = [visatec.Input("value", "float")]
    outputs = [visatec.Output("value", "float")]
    concurrent = True

    def open(self, context):
        self.id = context.node_id
        seen[self.id] = set()

    def process(self, context):
        seen[self.id].add(threading.get_ident())
        time.sleep(0.005)
        return context["value"]
