import visatec


class Scale(visatec.Node):
    type = "py.Scale"
    inputs = [visatec.Input("value", "float")]
    outputs = [visatec.Output("value", "float")]
    params = [visatec.Param("factor", doc="no default and no type")]

    def process(self, context):
        return context["value"] * 2
