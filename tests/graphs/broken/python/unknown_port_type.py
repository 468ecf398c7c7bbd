import visatec


class Blur(visatec.Node):
    type = "py.Blur"
    inputs = [visatec.Input("image", "imgae", "a typo in the type")]
    outputs = [visatec.Output("image", "image")]

    def process(self, context):
        return context["image"]
