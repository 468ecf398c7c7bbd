import visatec


class Scale(visatec.Node):
    type = "py.Scale"
    inputs = [visatec.Input("value", "float")]
    outputs = [visatec.Output("value", "float")]
    params = [visatec.Param("factor", 200.0, "out of its own range", minimum=0, maximum=10)]

    def process(self, context):
        return context["value"] * 2
