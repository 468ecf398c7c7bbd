import visatec


class Blur(visatec.Node):
    type = "Blur"
    outputs = [visatec.Output("image", "image")]

    def process(self, context):
        return None
