import visatec


class Scale(visatec.Node):
    type = "py.Scale"
    inputs = [visatec.Input("value", "float")]
    outputs = [visatec.Output("value", "float")]
    params = [visatec.Param("factor", 2.0, "the factor", minimum=0, maximum=10)]

    def process(self, context):
        return context["value"] * 2


class Count(visatec.Node):
    type = "py.Count"
    outputs = [visatec.Output("value", "float", "0, 1, 2, ...")]

    def process(self, context):
        if context.tick >= 2:
            context.end_of_stream()
        return float(context.tick)
