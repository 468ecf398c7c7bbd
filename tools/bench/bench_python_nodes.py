"""BM_PythonChain's hop: the Python twin of bench.Increment."""
import visatec


class Increment(visatec.Node):
    type = "py.Increment"
    inputs = [visatec.Input("value", "float", "a number")]
    outputs = [visatec.Output("value", "float", "value + 1")]

    def process(self, context):
        return context["value"] + 1.0
